// Memory of the benchmarks (see memory_plan.hpp). Each estimate counts the buffers that grow with
// the batch, as the implementation allocates them, in bytes: f = 4 (fp32), h = 2 (bf16), i32 = 4,
// i64 = 8; V, E, U the node, edge and global latent widths, h_e, h_n the first hidden widths of
// the core edge and node MLPs, S the steps. Fixed costs (libraries, thread stacks, the model) are
// the process's resident set when a case starts, which MemoryLimit::room() subtracts. Measured
// against peak RSS in docs/performance.md, "Memory".
#include "memory_plan.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pushgn/graph.hpp"
#include "pushgn/types.hpp"

namespace pushgn::bench {
namespace {

constexpr std::int64_t kF = 4, kH = 2, kI32 = 4, kI64 = 8;

// Sum of the layer widths of an MLP (every layer's output), and its input width.
std::int64_t widths(const MlpSpec& m) {
  std::int64_t w = 0;
  for (int x : m.layers) w += x;
  return w;
}

// Weights of an MLP: in x out per layer, plus a scale and shift per step (folded sets).
std::int64_t weight_count(const MlpSpec& m, int sets) {
  std::int64_t n = 0, in = m.input;
  for (int out : m.layers) n += in * out + 2LL * sets * out, in = out;
  return n;
}

}  // namespace

std::int64_t available_memory() {
  std::ifstream f("/proc/meminfo");
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream in(line.substr(13));
      std::int64_t kib = 0;
      in >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

std::int64_t peak_rss() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::int64_t>(u.ru_maxrss) * 1024;  // Linux: kilobytes
}

std::int64_t current_rss() {
  std::ifstream f("/proc/self/statm");
  std::int64_t size = 0, resident = 0;
  if (!(f >> size >> resident)) return 0;
  return resident * sysconf(_SC_PAGESIZE);
}

std::int64_t parse_bytes(const std::string& text) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    throw Error("memory size '" + text + "': not a number");
  }
  std::string unit = text.substr(used);
  if (unit.size() > 1 && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
  if (unit.size() > 1 && unit.back() == 'i') unit.pop_back();
  double scale = 1;
  if (unit.empty() || unit == "B" || unit == "b") {
    scale = 1;
  } else if (unit == "k" || unit == "K") {
    scale = 1024.0;
  } else if (unit == "m" || unit == "M") {
    scale = 1024.0 * 1024;
  } else if (unit == "g" || unit == "G") {
    scale = 1024.0 * 1024 * 1024;
  } else if (unit == "t" || unit == "T") {
    scale = 1024.0 * 1024 * 1024 * 1024;
  } else {
    throw Error("memory size '" + text + "': unknown unit (use k, M, G or T)");
  }
  if (!(x > 0) || !std::isfinite(x)) throw Error("memory size '" + text + "': must be positive");
  return static_cast<std::int64_t>(x * scale);
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (std::abs(bytes) >= 1024 && u < 4) bytes /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.2f %s", bytes, units[u]);
  return buf;
}

MemoryLimit MemoryLimit::of(std::int64_t option) {
  MemoryLimit m;
  m.explicit_limit = option > 0;
  m.bytes = option > 0 ? option : available_memory();
  return m;
}

std::int64_t MemoryLimit::room() const {
  // An explicit limit bounds the whole process; otherwise what the machine has free now (other
  // processes may have grown since the start).
  if (explicit_limit) return bytes - current_rss();
  const std::int64_t now = available_memory();
  return now > 0 ? now : INT64_MAX;
}

BatchShape BatchShape::complete(int objects, int batch) {
  const std::int64_t n = objects, b = batch;
  return {b * n, b * n * (n - 1), b};
}

// GraphBatch: node features with each node's shape and material rows and its relabelling (3 bytes),
// edge features, senders and receivers, node/edge offsets, pushers; the pushes it was built from
// (two Vec3 of doubles each).
std::int64_t graph_batch_bytes(const BatchShape& b) {
  return b.nodes * ((kNodeFeatures + kShapeFeatures + kMaterialFeatures) * kF + 3) +
         b.edges * (kEdgeFeatures * kF + 2 * kI32) + b.graphs * (2 * kI32) + b.graphs * (kPusherFeatures * kF + 6 * 8);
}

std::int64_t prediction_bytes(const BatchShape& b) {
  return b.nodes * kNodeFeatures * kF + b.edges * kEdgeFeatures * kF;
}

// A Predictor: its output (GraphPrediction, held by the caller) and one ChunkWorkspace per
// thread, sized for the largest chunk (executor.cpp: at most 768 rows of nodes + edges, or one
// graph); a workspace row holds at most every MLP's input and layer outputs (fp32, plus the
// bf16/int8 copies of the same rows: counted as a second fp32 set). The packed model is fixed.
std::int64_t pushgn_bytes(const Architecture& a, const BatchShape& b, int threads) {
  const std::int64_t per_graph = b.graphs > 0 ? (b.nodes + b.edges) / b.graphs : 0;
  const std::int64_t chunk_rows = std::min(b.nodes + b.edges, std::max<std::int64_t>(768, per_graph));
  std::int64_t row_floats = 0;
  for (const MlpSpec& m : a.mlps) row_floats += m.input + widths(m);
  const std::int64_t workers = std::min<std::int64_t>(std::max(1, threads), std::max<std::int64_t>(1, b.graphs));
  return prediction_bytes(b) + workers * chunk_rows * row_floats * kF * 2;
}

// reference_forward (Eigen, the whole batch at once): the peak is the core edge MLP of a step,
// where e [edges x E], the concatenated input [edges x (E + 2V + U)] and its first layer's output
// [edges x h_e] are live; per node v, incoming, node_in and the node MLP's widest two layers; per
// graph alike; node/edge graph indices; its output.
std::int64_t reference_bytes(const Architecture& a, const BatchShape& b) {
  const MlpSpec& ce = a.mlps[kCoreEdge];
  const MlpSpec& cn = a.mlps[kCoreNode];
  const std::int64_t edge = a.edge_latent + ce.input + ce.layers.front();
  const std::int64_t node = a.node_latent + a.edge_latent + cn.input + widths(cn) + a.node_in;
  const std::int64_t graph = 2 * a.global_latent + a.mlps[kCoreGlobal].input + widths(a.mlps[kCoreGlobal]);
  return (b.edges * edge + b.nodes * node + b.graphs * graph) * kF + (b.nodes + b.edges) * kI32 + prediction_bytes(b);
}

// TorchPeer (FoldedGraphNetwork::predict on to_tensors' input): the input tensors (features
// fp32, senders, receivers and node/edge graph indices int64) and the core edge MLP's peak, where
// every temporary of the statement lives until it ends: e, the three index_selects [2V + U], their
// cat [E + 2V + U], and at the last layer the hidden input (h_e) with the layer's product and
// addcmul result (2 x E); per node v, incoming, the node cat and the node MLP's two widest layers
// twice; its output.
std::int64_t torch_forward_bytes(const Architecture& a, const BatchShape& b) {
  const MlpSpec& ce = a.mlps[kCoreEdge];
  const MlpSpec& cn = a.mlps[kCoreNode];
  const std::int64_t input = b.nodes * (kNodeFeatures * kF + kI64) + b.edges * (kEdgeFeatures * kF + 3 * kI64);
  const std::int64_t edge = a.edge_latent + (ce.input - a.edge_latent) + ce.input +
                            std::max<std::int64_t>(2 * ce.layers.front(), ce.layers.front() + 2 * ce.layers.back());
  std::int64_t widest = 0;
  for (int w : cn.layers) widest = std::max<std::int64_t>(widest, w);
  const std::int64_t node = 2 * a.node_latent + a.edge_latent + 2 * cn.input + 4 * widest;
  const std::int64_t graph = 4 * a.global_latent + 2 * a.mlps[kCoreGlobal].input + 4 * widths(a.mlps[kCoreGlobal]);
  return input + (b.edges * edge + b.nodes * node + b.graphs * graph) * kF + prediction_bytes(b);
}

// OnednnPeer::prepare: chunks of about 1536 rows (a multiple of the cores), each a Chunk whose
// program keeps every buffer it made (buffer()/product_buffer() allocate anew at each call, so a
// step's hidden layers have buffers of their own per step) and its own reordered copy of every
// weight (one per primitive, per step). Per edge: raw and normalised features, e, gather, e_new,
// per step the first hidden layer (and in bf16 the converted e), encoder and decoder layers, the
// output, sender/receiver/graph indices; per node and graph the same for their buffers. Each
// primitive (matmul or reorder, with its descriptors and JIT kernel handle) also costs about
// kPrimitiveBytes (measured: the peak RSS beyond the buffers at 10 objects x 1000, 20 x 200).
constexpr std::int64_t kPrimitiveBytes = 16 << 10;
std::int64_t onednn_bytes(const Architecture& a, const BatchShape& b, int cores, bool bf16) {
  const int V = a.node_latent, E = a.edge_latent, U = a.global_latent, S = a.steps;
  const MlpSpec& ce = a.mlps[kCoreEdge];
  const MlpSpec& cn = a.mlps[kCoreNode];
  const MlpSpec& cg = a.mlps[kCoreGlobal];
  const std::int64_t he = ce.layers.front(), hn = cn.layers.front();
  const std::int64_t p = bf16 ? kH : kF;                          // a product buffer's element
  const auto hidden = [&](const MlpSpec& m, std::size_t first) {  // the hidden layers a chain adds
    std::int64_t w = 0;
    for (std::size_t l = first; l + 1 < m.layers.size(); ++l) w += m.layers[l];
    return w;
  };
  const std::int64_t enc_e = widths(a.mlps[kEncoderEdge]) - E, dec_e = widths(a.mlps[kDecoderEdge]);
  const std::int64_t enc_n = widths(a.mlps[kEncoderNode]) - V, dec_n = widths(a.mlps[kDecoderNode]);
  const std::int64_t per_edge = (2 * kEdgeFeatures + 2 * E + he + enc_e + dec_e + kEdgeFeatures) * kF + 3 * kI32 +
                                S * (he + hidden(ce, 1)) * p + (bf16 ? S * E * kH : 0);
  const std::int64_t per_node =
      (2 * kNodeFeatures + 2 * V + 2 * he + (V + E) + hn + enc_n + dec_n + kNodeFeatures) * kF + kI32 +
      S * (hn + hidden(cn, 1)) * p + (bf16 ? S * (V + (V + E)) * kH : 0);
  const std::int64_t per_graph =
      (3 * U + he + hn + (U + V + E)) * kF + S * hidden(cg, 0) * p + (bf16 ? S * (U + cg.input) * kH : 0);
  // Chunks as OnednnPeer::Impl::prepare cuts them; every chunk reorders all weights (the core
  // MLPs once per step).
  const double rows = static_cast<double>(b.nodes + b.edges);
  const std::int64_t per_core = std::max<std::int64_t>(1, std::llround(rows / (std::max(1, cores) * 1536.0)));
  const std::int64_t chunks = std::min<std::int64_t>(b.graphs, std::max(1, cores) * per_core);
  std::int64_t weights = 0;
  for (int id : {kEncoderNode, kEncoderEdge, kDecoderNode, kDecoderEdge}) weights += weight_count(a.mlps[id], 1) * kF;
  for (int id : {kCoreEdge, kCoreNode, kCoreGlobal}) weights += S * weight_count(a.mlps[id], 1) * p;
  // Primitives of a chunk: a matmul per layer of the encoders and decoders; per step the split
  // first layers (sender/receiver, graph, edge; graph and node for the node MLP), the rest of
  // the core layers; in bf16 also a reorder of each latent input (v, e, u, node_in, global_in).
  std::int64_t primitives = 0;
  for (int id : {kEncoderNode, kEncoderEdge, kDecoderNode, kDecoderEdge})
    primitives += static_cast<std::int64_t>(a.mlps[id].layers.size());
  primitives += S * (3 + 2 + static_cast<std::int64_t>(ce.layers.size() - 1 + cn.layers.size() - 1 + cg.layers.size()) +
                     (bf16 ? 5 : 0));
  return b.edges * per_edge + b.nodes * per_node + b.graphs * per_graph +
         chunks * (weights + primitives * kPrimitiveBytes) + prediction_bytes(b);
}

// aggregation_rows: fp32 edge features [edges x 96] and sums [nodes x 96], receivers, offsets
// and the shuffled order; SuiteSparse's incidence (CHOLMOD and CXSparse, a value and a row index
// per edge each) and its double column-major copies in and out.
std::int64_t aggregation_bytes(std::int64_t nodes, std::int64_t edges) {
  const std::int64_t cols = 96;
  return (edges * cols + nodes * cols) * kF + edges * 2 * kI32 + nodes * 2 * kI32 + 2 * edges * (8 + 4 + 8) +
         (edges + nodes) * cols * 8;
}

// native::Network::train_step: per MLP application (every step) the tape keeps its assembled
// input and every layer's batch-normalised pre-activation and output; backward's gradients
// reuse one set per MLP (input and layers); the latents of every step (v, e, u: S + 1 each),
// incoming and sums per step; the batch (features, targets, indices).
std::int64_t native_train_bytes(const Architecture& a, const BatchShape& b) {
  const std::int64_t S = a.steps;
  const auto tape = [S](const MlpSpec& m, bool core) {
    return (core ? S : 1) * (m.input + 2 * widths(m)) + m.input + widths(m);
  };
  const std::int64_t edge = tape(a.mlps[kEncoderEdge], false) + tape(a.mlps[kDecoderEdge], false) +
                            tape(a.mlps[kCoreEdge], true) + (S + 1) * a.edge_latent + 2 * kEdgeFeatures;
  const std::int64_t node = tape(a.mlps[kEncoderNode], false) + tape(a.mlps[kDecoderNode], false) +
                            tape(a.mlps[kCoreNode], true) + S * a.edge_latent + (S + 1) * a.node_latent +
                            2 * kNodeFeatures + kPusherFeatures;
  const std::int64_t graph =
      tape(a.mlps[kCoreGlobal], true) + S * (a.node_latent + a.edge_latent) + (S + 1) * a.global_latent;
  return (b.edges * edge + b.nodes * node + b.graphs * graph) * kF + (b.nodes + 3 * b.edges) * kI32 +
         4 * a.parameter_count() * kF;  // parameters, gradients, Adam's two moments
}

// LibTorch autograd: per MLP application (every step) the graph saves its input (the cat) and
// per layer the linear output and the ReLU output (batch norm saves its input, the linear
// output, and per-column statistics); the core edge MLP's three index_selects feed the cat and
// are not saved, but the residual sums are new tensors per step; backward frees the saved
// tensors as it goes, its gradients no larger than one step's; the input tensors (int64
// indices) and their targets.
std::int64_t torch_train_bytes(const Architecture& a, const BatchShape& b) {
  const auto saved = [](const MlpSpec& m) { return m.input + 2 * widths(m); };
  const std::int64_t S = a.steps;
  const MlpSpec& ce = a.mlps[kCoreEdge];
  const std::int64_t edge = saved(a.mlps[kEncoderEdge]) + saved(a.mlps[kDecoderEdge]) +
                            S * (saved(ce) + a.edge_latent) + ce.input + 2 * widths(ce);
  const std::int64_t node =
      saved(a.mlps[kEncoderNode]) + saved(a.mlps[kDecoderNode]) + S * (saved(a.mlps[kCoreNode]) + a.node_latent);
  const std::int64_t graph = S * (saved(a.mlps[kCoreGlobal]) + a.global_latent);
  const std::int64_t input =
      b.nodes * (2 * kNodeFeatures * kF + kI64) + b.edges * (2 * kEdgeFeatures * kF + 3 * kI64) + b.graphs * kF * 2;
  return input + (b.edges * edge + b.nodes * node + b.graphs * graph) * kF + 4 * a.parameter_count() * kF;
}

}  // namespace pushgn::bench
