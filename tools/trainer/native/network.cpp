// Training-mode forward and backward of the graph network (docs/model.md; layout in network.hpp).
#include "trainer/native/network.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "pushgn/node_inputs.hpp"
#include "pushgn/random_bits.hpp"
#include "pushgn/types.hpp"
#include "pushgn/wiring.hpp"
#include "trainer/loss.hpp"
#include "trainer/native/core_steps.hpp"
#include "trainer/native/mlp_tape.hpp"

namespace pushgn::train::native {
namespace {

// The standard uniform double of 53 random bits (the same on every platform, unlike std's
// distributions).
double uniform01(std::mt19937_64& rng) { return unit_double(rng()); }

}  // namespace

template <class T>
struct Network<T>::Workspace {
  Rows<T> xn, xe, tn, te;       // normalised inputs and targets
  std::vector<float> node_raw;  // node input rows before normalisation
  MlpTape<T> enc_node, enc_edge, dec_node, dec_edge;
  CoreSteps<T> steps;  // the process steps: latents, tapes, gradients
  Rows<T> proj, scratch;
  std::vector<T> partial;  // per-chunk column sums (mlp_tape.cpp)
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
  const bool delta = a.output == OutputMode::delta;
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
  if (schema.has(NodeInputGroup::material) && b.materials.size() != nodes * kMaterialFeatures)
    throw Error("native trainer: batch without its materials");
  write_node_inputs(schema,
                    {b.nodes.data(), b.pushers.data(), b.node_graph.data(),
                     b.shapes.empty() ? nullptr : b.shapes.data(), b.materials.data()},
                    nodes, w.node_raw.data());
  normalise(w.xn, w.node_raw, nullptr, nodes, schema.width(), norm_.node_in);
  normalise(w.xe, b.edges, nullptr, edges, kEdgeFeatures, norm_.edge_in);
  normalise(w.tn, b.after_nodes, delta ? &b.nodes : nullptr, nodes, kNodeFeatures, norm_.node_out);
  normalise(w.te, b.after_edges, delta ? &b.edges : nullptr, edges, kEdgeFeatures, norm_.edge_out);

  using Block = InputBlock<T>;
  const CoreGraph graph{
      nodes, edges, graphs, b.senders.data(), b.receivers.data(), b.node_graph.data(), b.edge_graph.data()};
  CoreSteps<T>& cs = w.steps;
  core_prepare(a, graph, cs);

  // ---- forward ----
  {
    const Block xn[] = {{&w.xn, nullptr, nullptr}};
    mlp_forward<T>(ops, layout_.mlps[kEncoderNode], P, R, 0, xn, nodes, w.enc_node, w.proj, w.partial);
    assign(cs.v[0], w.enc_node.output());
    if (edges > 0) {
      const Block xe[] = {{&w.xe, nullptr, nullptr}};
      mlp_forward<T>(ops, layout_.mlps[kEncoderEdge], P, R, 0, xe, edges, w.enc_edge, w.proj, w.partial);
      assign(cs.e[0], w.enc_edge.output());
    } else {
      cs.e[0].zero(0, el);
    }
    cs.u[0].zero(graphs, ul);
  }
  core_forward<T>(ops, a, layout_, P, R, graph, w.steps, w.proj, w.partial);
  {
    const Block v[] = {{&cs.v[steps], nullptr, nullptr}};
    mlp_forward<T>(ops, layout_.mlps[kDecoderNode], P, R, 0, v, nodes, w.dec_node, w.proj, w.partial);
    if (edges > 0) {
      const Block e[] = {{&cs.e[steps], nullptr, nullptr}};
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
  cs.dv.zero(nodes, vl);
  cs.de.zero(edges, el);
  cs.du.zero(graphs, ul);
  {
    const Block v[] = {{&cs.v[steps], nullptr, &cs.dv}};
    mlp_backward<T>(ops, layout_.mlps[kDecoderNode], P, G, 0, v, w.dec_node, w.scratch, w.partial);
    if (edges > 0) {
      const Block e[] = {{&cs.e[steps], nullptr, &cs.de}};
      mlp_backward<T>(ops, layout_.mlps[kDecoderEdge], P, G, 0, e, w.dec_edge, w.scratch, w.partial);
    }
  }
  core_backward<T>(ops, a, layout_, P, G, graph, w.steps, w.scratch, w.partial);
  {
    assign(w.enc_node.output_grad(), cs.dv);
    const Block xn[] = {{&w.xn, nullptr, nullptr}};
    mlp_backward<T>(ops, layout_.mlps[kEncoderNode], P, G, 0, xn, w.enc_node, w.scratch, w.partial);
    if (edges > 0) {
      assign(w.enc_edge.output_grad(), cs.de);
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
