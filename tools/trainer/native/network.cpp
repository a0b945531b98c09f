// Training-mode forward and backward of the graph network (docs/model.md; layout in network.hpp).
#include "native/network.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "loss.hpp"
#include "pushgn/node_inputs.hpp"
#include "pushgn/types.hpp"
#include "pushgn/wiring.hpp"

namespace pushgn::train::native {
namespace {

// A row-major matrix whose storage only grows: reshaping to a size seen before allocates nothing.
template <class T>
struct Rows {
  std::vector<T> data;
  std::size_t rows = 0, cols = 0;

  void shape(std::size_t r, std::size_t c) {
    rows = r;
    cols = c;
    if (data.size() < r * c) data.resize(r * c);
  }
  void zero(std::size_t r, std::size_t c) {
    shape(r, c);
    std::fill_n(data.begin(), r * c, T(0));
  }
  T* ptr() { return data.data(); }
  const T* ptr() const { return data.data(); }
  T* row(std::size_t i) { return data.data() + i * cols; }
  const T* row(std::size_t i) const { return data.data() + i * cols; }
};

// What the backward pass needs of one layer application.
template <class T>
struct LayerTape {
  Rows<T> xhat;         // batch-normalised pre-activations (batch-normed layers only)
  Rows<T> act;          // the layer's output
  Rows<T> grad;         // gradient of the loss with respect to act (then reused for the pre-activation)
  std::vector<T> istd;  // 1 / sqrt(batch variance + eps) per column
  // Per-column batch-norm sums and factors, kept here so that a warm step allocates nothing.
  std::vector<double> sum_a, sum_b;
  std::vector<T> k, mean_a, mean_b;
};

template <class T>
struct MlpTape {
  std::vector<LayerTape<T>> layers;
  std::size_t rows = 0;
  const Rows<T>& output() const { return layers.back().act; }
  Rows<T>& output_grad() { return layers.back().grad; }
};

// One block of a first layer's input: the rows of x times columns [col, col + x.cols) of the
// weight, taken row for row or gathered by `index` (output row -> row of x).
template <class T>
struct InputBlock {
  const Rows<T>* x = nullptr;
  const std::int32_t* index = nullptr;
  Rows<T>* dx = nullptr;  // where the block's input gradient accumulates; null: not needed
};

// y = x (the used rows only; copying the vectors would copy their whole capacity).
template <class T>
void assign(Rows<T>& y, const Rows<T>& x) {
  y.shape(x.rows, x.cols);
  std::copy_n(x.data.begin(), x.rows * x.cols, y.data.begin());
}

// y = a + b.
template <class T>
void assign_sum(Rows<T>& y, const Rows<T>& a, const Rows<T>& b) {
  y.shape(a.rows, a.cols);
  const std::size_t n = a.rows * a.cols;
  for (std::size_t i = 0; i < n; ++i) y.data[i] = a.data[i] + b.data[i];
}

// y[r] += x[index[r]] for every row r of y.
template <class T>
void add_gathered(Rows<T>& y, const Rows<T>& x, const std::int32_t* index) {
  for (std::size_t r = 0; r < y.rows; ++r) {
    T* out = y.row(r);
    const T* in = x.row(static_cast<std::size_t>(index[r]));
    for (std::size_t c = 0; c < y.cols; ++c) out[c] += in[c];
  }
}

// y[index[r]] += x[r] for every row r of x, in ascending r (a fixed summation order).
template <class T>
void scatter_add(Rows<T>& y, const Rows<T>& x, const std::int32_t* index) {
  for (std::size_t r = 0; r < x.rows; ++r) {
    T* out = y.row(static_cast<std::size_t>(index[r]));
    const T* in = x.row(r);
    for (std::size_t c = 0; c < x.cols; ++c) out[c] += in[c];
  }
}

// Mean aggregation: y[r] /= count[r] where count[r] > 0 (a zero count pooled nothing). The same
// division as the runtime's, so a trained model sees the pooled values it will be run with.
template <class T>
void divide_rows(Rows<T>& y, const std::vector<T>& count) {
  for (std::size_t r = 0; r < y.rows; ++r) {
    if (count[r] <= T(0)) continue;
    T* out = y.row(r);
    for (std::size_t c = 0; c < y.cols; ++c) out[c] /= count[r];
  }
}

// Element-wise passes run over chunks of this many rows (ops.for_each_chunk). The chunking does
// not depend on the thread count, and column sums are kept per chunk and added in chunk order:
// the same bytes for any number of threads.
constexpr std::size_t kChunkRows = 256;

std::size_t chunk_count(std::size_t rows) { return (rows + kChunkRows - 1) / kChunkRows; }

// sums[c] = sum over rows r of what f(r, sum) adds to sum[c], for c < cols, through per-chunk
// partial sums in `partial`: in T within a chunk (vectorised; 256 terms), in double across chunks.
template <class T, class F>
void column_sums(DenseOps<T>& ops, std::size_t rows, std::size_t cols, std::vector<T>& partial, double* sums, F f) {
  const std::size_t chunks = chunk_count(rows);
  if (partial.size() < chunks * cols) partial.resize(chunks * cols);
  ops.for_each_chunk(chunks, [&](std::size_t k) {
    T* part = partial.data() + k * cols;
    std::fill_n(part, cols, T(0));
    const std::size_t r1 = std::min(rows, (k + 1) * kChunkRows);
    for (std::size_t r = k * kChunkRows; r < r1; ++r) f(r, part);
  });
  std::fill_n(sums, cols, 0.0);
  for (std::size_t k = 0; k < chunks; ++k) {
    const T* part = partial.data() + k * cols;
    for (std::size_t c = 0; c < cols; ++c) sums[c] += double(part[c]);
  }
}

// f(r) for every row r < rows, chunked over the pool.
template <class T, class F>
void for_rows(DenseOps<T>& ops, std::size_t rows, F f) {
  ops.for_each_chunk(chunk_count(rows), [&](std::size_t k) {
    const std::size_t r1 = std::min(rows, (k + 1) * kChunkRows);
    for (std::size_t r = k * kChunkRows; r < r1; ++r) f(r);
  });
}

// Applies one MLP in training mode with normalisation set `set`; its first layer reads `blocks`.
template <class T>
void mlp_forward(DenseOps<T>& ops, const std::vector<LayerSlots>& slots, const T* params, T* running, int set,
                 std::span<const InputBlock<T>> blocks, std::size_t rows, MlpTape<T>& tape, Rows<T>& proj,
                 std::vector<T>& partial) {
  tape.rows = rows;
  tape.layers.resize(slots.size());
  for (std::size_t l = 0; l < slots.size(); ++l) {
    const LayerSlots& s = slots[l];
    LayerTape<T>& t = tape.layers[l];
    const std::size_t in = static_cast<std::size_t>(s.in), out = static_cast<std::size_t>(s.out);
    Rows<T>& pre = s.batch_norm ? t.xhat : t.act;
    pre.shape(rows, out);
    const T* w = params + s.weight;
    const T* b = params + s.bias;
    if (l == 0) {
      // The bias comes with the first block taken row for row (every MLP's first block is); a
      // gathered first block would start from the bias rows instead.
      const bool bias_first = blocks.front().index == nullptr;
      if (!bias_first) {
        for (std::size_t r = 0; r < rows; ++r) std::copy(b, b + out, pre.row(r));
      }
      std::size_t col = 0;
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        const InputBlock<T>& blk = blocks[i];
        const std::size_t width = blk.x->cols;
        if (blk.index != nullptr) {
          proj.shape(blk.x->rows, out);
          ops.forward(blk.x->rows, width, out, blk.x->ptr(), width, w + col, in, nullptr, proj.ptr(), out, false);
          add_gathered(pre, proj, blk.index);
        } else {
          const bool first = i == 0 && bias_first;
          ops.forward(rows, width, out, blk.x->ptr(), width, w + col, in, first ? b : nullptr, pre.ptr(), out, !first);
        }
        col += width;
      }
    } else {
      // Later layers start from the bias rows: the bias as the products' epilogue shift (added
      // last) moved the fp32 gradients 2-3e-3 from LibTorch's fp64 ones on jittered weights
      // (test_native_gradients), against 1e-5 this way.
      for (std::size_t r = 0; r < rows; ++r) std::copy(b, b + out, pre.row(r));
      ops.forward(rows, in, out, tape.layers[l - 1].act.ptr(), in, w, in, nullptr, pre.ptr(), out, true);
    }
    if (s.batch_norm) {
      if (rows < 2) throw Error("native trainer: batch norm needs at least 2 rows per batch");
      const T* gamma = params + s.gamma + static_cast<std::size_t>(set) * out;
      const T* beta = params + s.beta + static_cast<std::size_t>(set) * out;
      T* run_mean = running + s.running_mean + static_cast<std::size_t>(set) * out;
      T* run_var = running + s.running_var + static_cast<std::size_t>(set) * out;
      std::vector<double>& mean = t.sum_a;
      std::vector<double>& var = t.sum_b;
      mean.resize(out);
      var.resize(out);
      column_sums(ops, rows, out, partial, mean.data(), [&](std::size_t r, T* sum) {
        const T* z = pre.row(r);
        for (std::size_t c = 0; c < out; ++c) sum[c] += z[c];
      });
      t.istd.resize(out);
      t.k.resize(out);
      for (std::size_t c = 0; c < out; ++c) {
        mean[c] /= double(rows);
        t.k[c] = T(mean[c]);
      }
      const T* mean_t = t.k.data();
      column_sums(ops, rows, out, partial, var.data(), [&](std::size_t r, T* sum) {
        const T* z = pre.row(r);
        for (std::size_t c = 0; c < out; ++c) {
          const T d = z[c] - mean_t[c];
          sum[c] += d * d;
        }
      });
      for (std::size_t c = 0; c < out; ++c) {
        var[c] /= double(rows);  // biased: what normalises the batch
        t.istd[c] = T(1.0 / std::sqrt(var[c] + kBatchNormEps));
        const double unbiased = var[c] * double(rows) / double(rows - 1);  // what the running estimate tracks
        run_mean[c] = T((1 - kBatchNormMomentum) * double(run_mean[c]) + kBatchNormMomentum * mean[c]);
        run_var[c] = T((1 - kBatchNormMomentum) * double(run_var[c]) + kBatchNormMomentum * unbiased);
      }
      t.act.shape(rows, out);
      const T* istd = t.istd.data();
      const bool relu = s.relu;
      for_rows(ops, rows, [&](std::size_t r) {
        T* xh = pre.row(r);
        T* a = t.act.row(r);
        for (std::size_t c = 0; c < out; ++c) {
          xh[c] = (xh[c] - mean_t[c]) * istd[c];
          const T y = gamma[c] * xh[c] + beta[c];
          a[c] = relu ? std::max(y, T(0)) : y;
        }
      });
    } else if (s.relu) {
      for_rows(ops, rows, [&](std::size_t r) {
        T* a = t.act.row(r);
        for (std::size_t c = 0; c < out; ++c) a[c] = std::max(a[c], T(0));
      });
    }
  }
}

// Backward through one MLP application: expects tape.output_grad() to hold the gradient of the
// loss with respect to the MLP's output; accumulates parameter gradients into `grads` and the
// input gradients into the blocks' dx.
template <class T>
void mlp_backward(DenseOps<T>& ops, const std::vector<LayerSlots>& slots, const T* params, T* grads, int set,
                  std::span<const InputBlock<T>> blocks, MlpTape<T>& tape, Rows<T>& scratch, std::vector<T>& partial) {
  const std::size_t rows = tape.rows;
  for (std::size_t l = slots.size(); l-- > 0;) {
    const LayerSlots& s = slots[l];
    LayerTape<T>& t = tape.layers[l];
    const std::size_t in = static_cast<std::size_t>(s.in), out = static_cast<std::size_t>(s.out);
    Rows<T>& d = t.grad;
    if (s.relu) {
      for_rows(ops, rows, [&](std::size_t r) {
        T* dr = d.row(r);
        const T* ar = t.act.row(r);
        for (std::size_t c = 0; c < out; ++c) dr[c] = ar[c] > T(0) ? dr[c] : T(0);
      });
    }
    if (s.batch_norm) {
      const T* gamma = params + s.gamma + static_cast<std::size_t>(set) * out;
      T* dgamma = grads + s.gamma + static_cast<std::size_t>(set) * out;
      T* dbeta = grads + s.beta + static_cast<std::size_t>(set) * out;
      std::vector<double>& sums = t.sum_a;  // [sum d | sum d xhat]
      sums.resize(2 * out);
      column_sums(ops, rows, 2 * out, partial, sums.data(), [&](std::size_t r, T* sum) {
        const T* dr = d.row(r);
        const T* xr = t.xhat.row(r);
        for (std::size_t c = 0; c < out; ++c) {
          sum[c] += dr[c];
          sum[out + c] += dr[c] * xr[c];
        }
      });
      std::vector<T>& k = t.k;
      std::vector<T>& mean_d = t.mean_a;
      std::vector<T>& mean_dx = t.mean_b;
      k.resize(out);
      mean_d.resize(out);
      mean_dx.resize(out);
      for (std::size_t c = 0; c < out; ++c) {
        dgamma[c] += T(sums[out + c]);
        dbeta[c] += T(sums[c]);
        k[c] = gamma[c] * t.istd[c];
        mean_d[c] = T(sums[c] / double(rows));
        mean_dx[c] = T(sums[out + c] / double(rows));
      }
      // d(pre-activation) = gamma istd (d - mean(d) - xhat mean(d xhat)).
      for_rows(ops, rows, [&](std::size_t r) {
        T* dr = d.row(r);
        const T* xr = t.xhat.row(r);
        for (std::size_t c = 0; c < out; ++c) dr[c] = k[c] * (dr[c] - mean_d[c] - xr[c] * mean_dx[c]);
      });
    }
    {
      std::vector<double>& db_sum = t.sum_b;
      db_sum.resize(out);
      column_sums(ops, rows, out, partial, db_sum.data(), [&](std::size_t r, T* sum) {
        const T* dr = d.row(r);
        for (std::size_t c = 0; c < out; ++c) sum[c] += dr[c];
      });
      T* db = grads + s.bias;
      for (std::size_t c = 0; c < out; ++c) db[c] += T(db_sum[c]);
    }
    const T* w = params + s.weight;
    T* dw = grads + s.weight;
    if (l > 0) {
      LayerTape<T>& prev = tape.layers[l - 1];
      ops.backward_weight(rows, in, out, d.ptr(), out, prev.act.ptr(), in, dw, in);
      prev.grad.shape(rows, in);
      ops.backward_data(rows, in, out, d.ptr(), out, w, in, prev.grad.ptr(), in, false);
      continue;
    }
    std::size_t col = 0;
    for (const InputBlock<T>& blk : blocks) {
      const std::size_t width = blk.x->cols, src = blk.x->rows;
      const Rows<T>* dy = &d;
      if (blk.index != nullptr) {  // the adjoint of the gather: a scatter-add onto the source rows
        scratch.zero(src, out);
        scatter_add(scratch, d, blk.index);
        dy = &scratch;
      }
      ops.backward_weight(src, width, out, dy->ptr(), out, blk.x->ptr(), width, dw + col, in);
      if (blk.dx != nullptr)
        ops.backward_data(src, width, out, dy->ptr(), out, w + col, in, blk.dx->ptr(), width, true);
      col += width;
    }
  }
}

// The standard uniform double of 53 random bits (the same on every platform, unlike std's
// distributions).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

template <class T>
struct Network<T>::Workspace {
  Rows<T> xn, xe, tn, te;                              // normalised inputs and targets
  std::vector<float> node_raw;                         // node input rows before normalisation
  std::vector<Rows<T>> v, e, u;                        // latent states before each step and after the last
  std::vector<T> in_degree, graph_nodes, graph_edges;  // mean aggregation: the counts divided by
  MlpTape<T> enc_node, enc_edge, dec_node, dec_edge;
  std::vector<std::array<MlpTape<T>, 3>> core;  // per step, in kCoreUpdates order
  // Per step and update, the pooled input blocks (sums or means of this step's new latents), and
  // their gradients during the backward pass; other blocks leave theirs unused.
  std::vector<std::array<std::array<Rows<T>, 4>, 3>> pooled;
  std::array<std::array<Rows<T>, 4>, 3> dpooled;
  Rows<T> empty;  // the update of a set without rows (a batch without edges)
  Rows<T> dv, de, du;
  Rows<T> proj, scratch;
  std::vector<T> partial;  // per-chunk column sums (column_sums)
};

ParameterLayout parameter_layout(const Architecture& arch) {
  arch.validate();
  ParameterLayout layout;
  std::size_t& offset = layout.parameters;
  std::size_t& running = layout.running_statistics;
  for (int m = 0; m < kMlpCount; ++m) {
    const MlpSpec& spec = arch.mlps[m];  // validate() checked the widths against the graph's
    const int sets = arch.norm_sets(static_cast<MlpId>(m));
    int in = spec.input;
    for (std::size_t l = 0; l < spec.layers.size(); ++l) {
      LayerSlots s;
      s.in = in;
      s.out = spec.layers[l];
      s.sets = sets;
      const bool hidden = l + 1 < spec.layers.size();
      s.batch_norm = arch.batch_norm && hidden;
      s.relu = hidden || spec.activate_final;
      const std::size_t io = static_cast<std::size_t>(s.in) * s.out, so = static_cast<std::size_t>(sets) * s.out;
      s.weight = offset;
      offset += io;
      s.bias = offset;
      offset += static_cast<std::size_t>(s.out);
      if (s.batch_norm) {
        s.gamma = offset;
        offset += so;
        s.beta = offset;
        offset += so;
        s.running_mean = running;
        running += so;
        s.running_var = running;
        running += so;
      }
      layout.mlps[m].push_back(s);
      in = s.out;
    }
  }
  return layout;
}

template <class T>
Network<T>::Network(const Architecture& arch, const Normalisation& norm, std::unique_ptr<DenseOps<T>> ops)
    : arch_(arch),
      norm_(norm),
      ops_(std::move(ops)),
      layout_(parameter_layout(arch)),
      ws_(std::make_unique<Workspace>()) {
  if (!ops_) throw Error("native trainer: no dense operations");
  params_.assign(layout_.parameters, T(0));
  grads_.assign(layout_.parameters, T(0));
  running_.assign(layout_.running_statistics, T(0));
  initialise(1);
}

template <class T>
Network<T>::~Network() = default;

template <class T>
void Network<T>::initialise(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (const auto& layers : layout_.mlps) {
    for (const LayerSlots& s : layers) {
      const double bound = 1.0 / std::sqrt(static_cast<double>(s.in));
      const std::size_t io = static_cast<std::size_t>(s.in) * s.out, so = static_cast<std::size_t>(s.sets) * s.out;
      for (std::size_t i = 0; i < io; ++i) params_[s.weight + i] = T((2 * uniform01(rng) - 1) * bound);
      for (int i = 0; i < s.out; ++i) params_[s.bias + i] = T((2 * uniform01(rng) - 1) * bound);
      if (s.batch_norm) {
        std::fill_n(params_.begin() + s.gamma, so, T(1));
        std::fill_n(params_.begin() + s.beta, so, T(0));
        std::fill_n(running_.begin() + s.running_mean, so, T(0));
        std::fill_n(running_.begin() + s.running_var, so, T(1));
      }
    }
  }
}

template <class T>
double Network<T>::train_step(const PushBatch& b) {
  Workspace& w = *ws_;
  DenseOps<T>& ops = *ops_;
  const Architecture& a = arch_;
  const std::size_t graphs = static_cast<std::size_t>(b.graphs), nodes = static_cast<std::size_t>(b.total_nodes()),
                    edges = static_cast<std::size_t>(b.total_edges());
  if (graphs < 2) throw Error("native trainer: a batch needs at least 2 graphs (batch norm needs statistics)");
  if (b.nodes.size() != nodes * kNodeFeatures || b.after_nodes.size() != nodes * kNodeFeatures ||
      b.edges.size() != edges * kEdgeFeatures || b.after_edges.size() != edges * kEdgeFeatures ||
      b.senders.size() != edges || b.receivers.size() != edges) {
    throw Error("native trainer: inconsistent batch arrays");
  }
  const std::size_t vl = static_cast<std::size_t>(a.node_latent), el = static_cast<std::size_t>(a.edge_latent),
                    ul = static_cast<std::size_t>(a.global_latent), steps = static_cast<std::size_t>(a.steps);
  const bool delta = a.output == OutputMode::delta, residual = a.residual;
  T* P = params_.data();
  T* R = running_.data();
  std::fill(grads_.begin(), grads_.end(), T(0));
  T* G = grads_.data();

  // Normalised inputs and targets.
  auto normalise = [](Rows<T>& out, const std::vector<float>& x, const std::vector<float>* minus, std::size_t rows,
                      int cols, const FeatureNorm& n) {
    out.shape(rows, static_cast<std::size_t>(cols));
    for (std::size_t r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const std::size_t i = r * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
        const T raw = T(x[i]) - (minus ? T((*minus)[i]) : T(0));
        out.data[i] = (raw - T(n.mean[c])) / T(n.std[c]);
      }
    }
  };
  // Node input rows (docs/model.md, "Node inputs"), then normalised.
  const NodeInputSchema schema = node_input_schema(a);
  if (schema.has(NodeInputGroup::pusher) && b.pushers.size() != graphs * kPusherFeatures)
    throw Error("native trainer: batch without its pushers");
  w.node_raw.resize(nodes * static_cast<std::size_t>(schema.width()));
  write_node_inputs(schema, {b.nodes.data(), b.pushers.data(), b.node_graph.data()}, nodes, w.node_raw.data());
  normalise(w.xn, w.node_raw, nullptr, nodes, schema.width(), norm_.node_in);
  normalise(w.xe, b.edges, nullptr, edges, kEdgeFeatures, norm_.edge_in);
  normalise(w.tn, b.after_nodes, delta ? &b.nodes : nullptr, nodes, kNodeFeatures, norm_.node_out);
  normalise(w.te, b.after_edges, delta ? &b.edges : nullptr, edges, kEdgeFeatures, norm_.edge_out);

  using Block = InputBlock<T>;
  const std::int32_t* senders = b.senders.data();
  const std::int32_t* receivers = b.receivers.data();
  const std::int32_t* node_graph = b.node_graph.data();
  const std::int32_t* edge_graph = b.edge_graph.data();

  // Mean aggregation's counts: incoming edges per node, nodes and edges per graph.
  const bool mean = a.aggregation == Aggregation::mean;
  if (mean) {
    w.in_degree.assign(nodes, T(0));
    w.graph_nodes.assign(graphs, T(0));
    w.graph_edges.assign(graphs, T(0));
    for (std::size_t k = 0; k < edges; ++k) {
      w.in_degree[static_cast<std::size_t>(receivers[k])] += T(1);
      w.graph_edges[static_cast<std::size_t>(edge_graph[k])] += T(1);
    }
    for (std::size_t i = 0; i < nodes; ++i) w.graph_nodes[static_cast<std::size_t>(node_graph[i])] += T(1);
  }

  // ---- forward ----
  w.v.resize(steps + 1);
  w.e.resize(steps + 1);
  w.u.resize(steps + 1);
  w.core.resize(steps);
  {
    const Block xn[] = {{&w.xn, nullptr, nullptr}};
    mlp_forward<T>(ops, layout_.mlps[kEncoderNode], P, R, 0, xn, nodes, w.enc_node, w.proj, w.partial);
    assign(w.v[0], w.enc_node.output());
    if (edges > 0) {
      const Block xe[] = {{&w.xe, nullptr, nullptr}};
      mlp_forward<T>(ops, layout_.mlps[kEncoderEdge], P, R, 0, xe, edges, w.enc_edge, w.proj, w.partial);
      assign(w.e[0], w.enc_edge.output());
    } else {
      w.e[0].zero(0, el);
    }
    w.u[0].zero(graphs, ul);
  }
  // The wiring (pushgn/wiring.hpp): rows, latents, indices and counts by latent set and route.
  const auto at = [](LatentSet x) { return static_cast<std::size_t>(x); };
  const std::size_t rows_of[3] = {edges, nodes, graphs};  // LatentSet order
  const auto state = [&](LatentSet x, std::size_t step) -> Rows<T>& {
    return x == LatentSet::edge ? w.e[step] : x == LatentSet::node ? w.v[step] : w.u[step];
  };
  const auto dstate = [&](LatentSet x) -> Rows<T>& {
    return x == LatentSet::edge ? w.de : x == LatentSet::node ? w.dv : w.du;
  };
  const auto update_of = [](LatentSet x) {  // the update that writes x
    std::size_t i = 0;
    while (kCoreUpdates[i].output != x) ++i;
    return i;
  };
  const auto updated = [&](LatentSet x, std::size_t step) -> const Rows<T>& {
    return rows_of[at(x)] == 0 ? w.empty : w.core[step][update_of(x)].output();
  };
  // Gathered routes: row -> source row; pooled routes: source row -> row.
  const auto index_of = [&](BlockRoute route, LatentSet rows, LatentSet source) -> const std::int32_t* {
    switch (route) {
      case BlockRoute::sender:
        return senders;
      case BlockRoute::receiver:
      case BlockRoute::to_receiver:
        return receivers;
      case BlockRoute::graph:
        return rows == LatentSet::edge ? edge_graph : node_graph;
      case BlockRoute::to_graph:
        return source == LatentSet::edge ? edge_graph : node_graph;
      case BlockRoute::own:
        break;
    }
    return nullptr;
  };
  const auto count_of = [&](BlockRoute route, LatentSet source) -> const std::vector<T>& {
    if (route == BlockRoute::to_receiver) return w.in_degree;
    return source == LatentSet::edge ? w.graph_edges : w.graph_nodes;
  };
  const auto pooled = [](BlockRoute route) {
    return route == BlockRoute::to_receiver || route == BlockRoute::to_graph;
  };
  w.pooled.resize(steps);
  w.empty.zero(0, el);

  for (std::size_t s = 0; s < steps; ++s) {
    const int set = static_cast<int>(s);
    for (std::size_t ci = 0; ci < kCoreUpdates.size(); ++ci) {
      const CoreUpdate& c = kCoreUpdates[ci];
      const std::size_t rows = rows_of[at(c.output)];
      std::array<Block, 4> in{};
      for (int b = 0; b < c.block_count; ++b) {
        const InputBlockSpec& spec = c.blocks[b];
        const Rows<T>& src = spec.updated ? updated(spec.source, s) : state(spec.source, s);
        const std::int32_t* index = index_of(spec.route, c.output, spec.source);
        if (pooled(spec.route)) {
          Rows<T>& sum = w.pooled[s][ci][static_cast<std::size_t>(b)];
          sum.zero(rows, static_cast<std::size_t>(latent_width(a, spec.source)));
          if (src.rows > 0) {
            scatter_add(sum, src, index);
            if (mean) divide_rows(sum, count_of(spec.route, spec.source));
          }
          in[static_cast<std::size_t>(b)] = {&sum, nullptr, nullptr};
        } else {
          in[static_cast<std::size_t>(b)] = {&src, index, nullptr};
        }
      }
      if (rows == 0) continue;
      mlp_forward<T>(ops, layout_.mlps[c.mlp], P, R, set, std::span<const Block>(in.data(), c.block_count), rows,
                     w.core[s][ci], w.proj, w.partial);
    }
    for (LatentSet x : {LatentSet::edge, LatentSet::node, LatentSet::global}) {
      const std::size_t width = static_cast<std::size_t>(latent_width(a, x));
      if (rows_of[at(x)] == 0) {
        state(x, s + 1).zero(0, width);
      } else if (residual) {
        assign_sum(state(x, s + 1), state(x, s), updated(x, s));
      } else {
        assign(state(x, s + 1), updated(x, s));
      }
    }
  }
  {
    const Block v[] = {{&w.v[steps], nullptr, nullptr}};
    mlp_forward<T>(ops, layout_.mlps[kDecoderNode], P, R, 0, v, nodes, w.dec_node, w.proj, w.partial);
    if (edges > 0) {
      const Block e[] = {{&w.e[steps], nullptr, nullptr}};
      mlp_forward<T>(ops, layout_.mlps[kDecoderEdge], P, R, 0, e, edges, w.dec_edge, w.proj, w.partial);
    }
  }

  // ---- loss (loss.hpp) and its gradient ----
  SquaredErrorLoss loss(static_cast<std::int64_t>(nodes), static_cast<std::int64_t>(edges));
  {
    const Rows<T>& y = w.dec_node.output();
    Rows<T>& dy = w.dec_node.output_grad();
    dy.zero(nodes, kNodeFeatures);
    for (std::size_t r = 0; r < nodes; ++r) {
      for (int c = 0; c < kLossNodeFeatures; ++c) {
        const double d = double(y.row(r)[c]) - double(w.tn.row(r)[c]);
        loss.add_node(d);
        dy.row(r)[c] = T(loss.node_gradient(d));
      }
    }
  }
  if (edges > 0) {
    const Rows<T>& y = w.dec_edge.output();
    Rows<T>& dy = w.dec_edge.output_grad();
    dy.shape(edges, kEdgeFeatures);
    for (std::size_t i = 0; i < edges * kEdgeFeatures; ++i) {
      const double d = double(y.data[i]) - double(w.te.data[i]);
      loss.add_edge(d);
      dy.data[i] = T(loss.edge_gradient(d));
    }
  }

  // ---- backward ----
  w.dv.zero(nodes, vl);
  w.de.zero(edges, el);
  w.du.zero(graphs, ul);
  {
    const Block v[] = {{&w.v[steps], nullptr, &w.dv}};
    mlp_backward<T>(ops, layout_.mlps[kDecoderNode], P, G, 0, v, w.dec_node, w.scratch, w.partial);
    if (edges > 0) {
      const Block e[] = {{&w.e[steps], nullptr, &w.de}};
      mlp_backward<T>(ops, layout_.mlps[kDecoderEdge], P, G, 0, e, w.dec_edge, w.scratch, w.partial);
    }
  }
  for (std::size_t s = steps; s-- > 0;) {
    const int set = static_cast<int>(s);
    for (std::size_t ci = kCoreUpdates.size(); ci-- > 0;) {
      const CoreUpdate& c = kCoreUpdates[ci];
      const std::size_t rows = rows_of[at(c.output)];
      if (rows == 0) continue;
      MlpTape<T>& tape = w.core[s][ci];
      // The update's output feeds the next state (all of its gradient; without residual the
      // step's input starts from zero) and the pooled blocks of the later updates.
      Rows<T>& dy = tape.output_grad();
      assign(dy, dstate(c.output));
      for (std::size_t cj = kCoreUpdates.size(); cj-- > ci + 1;) {
        const CoreUpdate& later = kCoreUpdates[cj];
        for (int b = 0; b < later.block_count; ++b) {
          const InputBlockSpec& spec = later.blocks[b];
          if (!spec.updated || spec.source != c.output) continue;
          add_gathered(dy, w.dpooled[cj][static_cast<std::size_t>(b)], index_of(spec.route, later.output, spec.source));
        }
      }
      if (!residual) dstate(c.output).zero(rows, static_cast<std::size_t>(latent_width(a, c.output)));
      std::array<Block, 4> in{};
      for (int b = 0; b < c.block_count; ++b) {
        const InputBlockSpec& spec = c.blocks[b];
        const std::size_t bi = static_cast<std::size_t>(b);
        if (pooled(spec.route)) {
          Rows<T>& d = w.dpooled[ci][bi];
          d.zero(rows, static_cast<std::size_t>(latent_width(a, spec.source)));
          in[bi] = {&w.pooled[s][ci][bi], nullptr, &d};
        } else {
          in[bi] = {&state(spec.source, s), index_of(spec.route, c.output, spec.source), &dstate(spec.source)};
        }
      }
      mlp_backward<T>(ops, layout_.mlps[c.mlp], P, G, set, std::span<const Block>(in.data(), c.block_count), tape,
                      w.scratch, w.partial);
      for (int b = 0; b < c.block_count && mean; ++b) {  // a mean passes 1/count of its gradient to each term
        const InputBlockSpec& spec = c.blocks[b];
        if (pooled(spec.route))
          divide_rows(w.dpooled[ci][static_cast<std::size_t>(b)], count_of(spec.route, spec.source));
      }
    }
  }
  {
    assign(w.enc_node.output_grad(), w.dv);
    const Block xn[] = {{&w.xn, nullptr, nullptr}};
    mlp_backward<T>(ops, layout_.mlps[kEncoderNode], P, G, 0, xn, w.enc_node, w.scratch, w.partial);
    if (edges > 0) {
      assign(w.enc_edge.output_grad(), w.de);
      const Block xe[] = {{&w.xe, nullptr, nullptr}};
      mlp_backward<T>(ops, layout_.mlps[kEncoderEdge], P, G, 0, xe, w.enc_edge, w.scratch, w.partial);
    }
  }
  return loss.value();
}

template <class T>
ModelParams Network<T>::export_params(const std::string& metadata_json) const {
  ModelParams p;
  p.arch = arch_;
  p.arch.batch_norm_folded = true;
  for (int m = 0; m < kMlpCount; ++m) {
    p.mlps[m].clear();
    for (const LayerSlots& s : layout_.mlps[m]) {
      LayerParams lp;
      lp.in = s.in;
      lp.out = s.out;
      lp.sets = s.sets;
      const std::size_t io = static_cast<std::size_t>(s.in) * s.out;
      for (std::size_t i = 0; i < io; ++i) lp.weight.push_back(static_cast<float>(params_[s.weight + i]));
      for (int set = 0; set < s.sets; ++set) {
        for (int c = 0; c < s.out; ++c) {
          const double bias = double(params_[s.bias + c]);
          if (s.batch_norm) {
            // BN(Wx + b) = scale (Wx) + scale (b - mu) + beta, scale = gamma / sqrt(var + eps).
            const std::size_t k = static_cast<std::size_t>(set) * s.out + c;
            const double scale =
                double(params_[s.gamma + k]) / std::sqrt(double(running_[s.running_var + k]) + kBatchNormEps);
            lp.scale.push_back(static_cast<float>(scale));
            lp.shift.push_back(static_cast<float>(scale * (bias - double(running_[s.running_mean + k])) +
                                                  double(params_[s.beta + k])));
          } else {
            lp.scale.push_back(1.0f);
            lp.shift.push_back(static_cast<float>(bias));
          }
        }
      }
      p.mlps[m].push_back(std::move(lp));
    }
  }
  p.node_in = norm_.node_in;
  p.edge_in = norm_.edge_in;
  p.node_out = norm_.node_out;
  p.edge_out = norm_.edge_out;
  p.metadata_json = metadata_json;
  p.validate();
  return p;
}

template class Network<float>;
template class Network<double>;

}  // namespace pushgn::train::native
