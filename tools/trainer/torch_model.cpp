// LibTorch modules of the network; batch norm folding per step (docs/model.md, "Batch norm").
#include "trainer/torch_model.hpp"

#include <string>

#include "pushgn/node_inputs.hpp"
#include "trainer/graph_network_flow.hpp"

namespace pushgn::train {
namespace {

torch::Tensor vector_tensor(const std::vector<float>& v) { return torch::tensor(v, torch::kFloat32); }

std::vector<float> tensor_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

torch::Tensor float_rows(const std::vector<float>& v, std::int64_t cols) {
  return torch::tensor(v, torch::kFloat32).reshape({static_cast<std::int64_t>(v.size()) / cols, cols});
}

torch::Tensor index_tensor(const std::vector<std::int32_t>& v) {
  return torch::tensor(std::vector<std::int64_t>(v.begin(), v.end()), torch::kInt64);
}

// Graph index of every row, from an offset array [graphs + 1].
torch::Tensor owners(const std::vector<std::int32_t>& offset) {
  std::vector<std::int64_t> owner(static_cast<std::size_t>(offset.back()));
  for (std::size_t g = 0; g + 1 < offset.size(); ++g) {
    for (std::int32_t i = offset[g]; i < offset[g + 1]; ++i) owner[i] = static_cast<std::int64_t>(g);
  }
  return torch::tensor(owner, torch::kInt64);
}

}  // namespace

GraphTensors to_tensors(const GraphBatch& batch) {
  GraphTensors g;
  g.graphs = batch.graphs();
  g.nodes = vector_tensor(batch.nodes).reshape({batch.total_nodes(), kNodeFeatures});
  g.edges = vector_tensor(batch.edges).reshape({batch.total_edges(), kEdgeFeatures});
  g.senders = index_tensor(batch.senders);
  g.receivers = index_tensor(batch.receivers);
  g.node_graph = owners(batch.node_offset);
  g.edge_graph = owners(batch.edge_offset);
  // Only models with pusher inputs read them (node_inputs), and only they need a batch to have them.
  if (batch.pushers.size() == static_cast<std::size_t>(batch.graphs()) * kPusherFeatures)
    g.pushers = vector_tensor(batch.pushers).reshape({batch.graphs(), kPusherFeatures});
  if (!batch.shapes.empty()) g.shapes = vector_tensor(batch.shapes).reshape({batch.total_nodes(), kShapeFeatures});
  if (batch.materials.size() == static_cast<std::size_t>(batch.total_nodes()) * kMaterialFeatures)
    g.materials = vector_tensor(batch.materials).reshape({batch.total_nodes(), kMaterialFeatures});
  return g;
}

namespace detail {
// The node input rows of docs/model.md, "Node inputs": the schema's groups side by side, each from
// its tensor (write_node_inputs is the same concatenation on plain arrays).
torch::Tensor node_inputs(const Architecture& arch, const GraphTensors& g) {
  const NodeInputSchema schema = node_input_schema(arch);
  std::vector<torch::Tensor> groups;
  for (int k = 0; k < schema.count; ++k) {
    switch (schema.groups[k]) {
      case NodeInputGroup::object:
        groups.push_back(g.nodes);
        break;
      case NodeInputGroup::pusher:
        if (!g.pushers.defined())
          throw Error("torch model: a model with pusher inputs got graphs without their pushers");
        groups.push_back(g.pushers.index_select(0, g.node_graph));
        break;
      case NodeInputGroup::shape:
        if (g.shapes.defined()) {
          groups.push_back(g.shapes);
        } else {  // every node a box
          groups.push_back(torch::cat({torch::ones({g.nodes.size(0), 1}, g.nodes.options()),
                                       torch::zeros({g.nodes.size(0), kShapeFeatures - 1}, g.nodes.options())},
                                      1));
        }
        break;
      case NodeInputGroup::material:
        if (!g.materials.defined())
          throw Error("torch model: a model with material inputs got graphs without their materials");
        groups.push_back(g.materials);
        break;
    }
  }
  return groups.size() == 1 ? groups[0] : torch::cat(groups, 1);
}
}  // namespace detail

TrainingBatch to_tensors(const PushBatch& b) {
  TrainingBatch t;
  t.input.graphs = b.graphs;
  t.input.nodes = float_rows(b.nodes, kNodeFeatures);
  t.input.edges = float_rows(b.edges, kEdgeFeatures);
  t.input.senders = index_tensor(b.senders);
  t.input.receivers = index_tensor(b.receivers);
  t.input.node_graph = index_tensor(b.node_graph);
  t.input.edge_graph = index_tensor(b.edge_graph);
  t.input.pushers = float_rows(b.pushers, kPusherFeatures);
  t.input.shapes = float_rows(b.shapes, kShapeFeatures);
  t.input.materials = float_rows(b.materials, kMaterialFeatures);
  t.after_nodes = float_rows(b.after_nodes, kNodeFeatures);
  t.after_edges = float_rows(b.after_edges, kEdgeFeatures);
  return t;
}

// ---- MLP ----

MlpImpl::MlpImpl(const MlpSpec& spec, int sets, bool batch_norm) : spec_(spec), sets_(sets) {
  int in = spec.input;
  for (std::size_t l = 0; l < spec.layers.size(); ++l) {
    const int out = spec.layers[l];
    linear_.push_back(register_module("linear" + std::to_string(l), torch::nn::Linear(in, out)));
    const bool hidden = l + 1 < spec.layers.size();
    if (batch_norm && hidden) {
      std::vector<torch::nn::BatchNorm1d> per_set;
      for (int s = 0; s < sets; ++s) {
        per_set.push_back(
            register_module("norm" + std::to_string(l) + "_" + std::to_string(s), torch::nn::BatchNorm1d(out)));
      }
      norm_.push_back(std::move(per_set));
    }
    in = out;
  }
}

torch::Tensor MlpImpl::forward(torch::Tensor x, int set) {
  if (x.size(0) == 0) return torch::zeros({0, spec_.layers.back()}, x.options());  // no rows (N = 1: no edges)
  for (std::size_t l = 0; l < linear_.size(); ++l) {
    x = linear_[l]->forward(x);
    if (l < norm_.size()) x = norm_[l][set]->forward(x);
    if (l + 1 < linear_.size() || spec_.activate_final) x = torch::relu(x);
  }
  return x;
}

std::vector<LayerParams> MlpImpl::folded() const {
  torch::NoGradGuard no_grad;
  std::vector<LayerParams> layers;
  for (std::size_t l = 0; l < linear_.size(); ++l) {
    const torch::nn::Linear& lin = linear_[l];
    LayerParams p;
    p.in = static_cast<int>(lin->weight.size(1));
    p.out = static_cast<int>(lin->weight.size(0));
    p.sets = sets_;
    p.weight = tensor_vector(lin->weight);
    for (int s = 0; s < sets_; ++s) {
      torch::Tensor scale = torch::ones({p.out}), shift = lin->bias.detach().clone();
      if (l < norm_.size()) {
        const auto& bn = norm_[l][s];
        // BN(Wx + b) = scale (Wx) + scale (b - mu) + beta, scale = gamma / sqrt(var + eps).
        scale = bn->weight.detach() / torch::sqrt(bn->running_var + bn->options.eps());
        shift = scale * (lin->bias.detach() - bn->running_mean) + bn->bias.detach();
      }
      const std::vector<float> sc = tensor_vector(scale), sh = tensor_vector(shift);
      p.scale.insert(p.scale.end(), sc.begin(), sc.end());
      p.shift.insert(p.shift.end(), sh.begin(), sh.end());
    }
    layers.push_back(std::move(p));
  }
  return layers;
}

// ---- GraphNetwork ----

GraphNetworkImpl::GraphNetworkImpl(const Architecture& arch, const Normalisation& norm) : arch_(arch) {
  arch_.validate();
  for (int m = 0; m < kMlpCount; ++m) {
    const auto id = static_cast<MlpId>(m);
    std::string name = mlp_name(id);
    for (char& c : name) c = c == '.' ? '_' : c;  // module names may not contain dots
    mlps_.push_back(register_module(name, Mlp(arch_.mlps[m], arch_.norm_sets(id), arch_.batch_norm)));
  }
  node_in_mean_ = register_buffer("node_in_mean", vector_tensor(norm.node_in.mean));
  node_in_std_ = register_buffer("node_in_std", vector_tensor(norm.node_in.std));
  edge_in_mean_ = register_buffer("edge_in_mean", vector_tensor(norm.edge_in.mean));
  edge_in_std_ = register_buffer("edge_in_std", vector_tensor(norm.edge_in.std));
  node_out_mean_ = register_buffer("node_out_mean", vector_tensor(norm.node_out.mean));
  node_out_std_ = register_buffer("node_out_std", vector_tensor(norm.node_out.std));
  edge_out_mean_ = register_buffer("edge_out_mean", vector_tensor(norm.edge_out.mean));
  edge_out_std_ = register_buffer("edge_out_std", vector_tensor(norm.edge_out.std));
}

NetworkOutput GraphNetworkImpl::forward(const GraphTensors& g) {
  return detail::run_graph_network(arch_, g,
                                   detail::normalised(detail::node_inputs(arch_, g), node_in_mean_, node_in_std_),
                                   detail::normalised(g.edges, edge_in_mean_, edge_in_std_),
                                   [this](MlpId id, int set, torch::Tensor x) { return mlps_[id]->forward(x, set); });
}

NetworkOutput GraphNetworkImpl::predict(const GraphTensors& g) {
  const NetworkOutput y = forward(g);
  const bool delta = arch_.output == OutputMode::delta;
  return {detail::denormalised(y.nodes, node_out_mean_, node_out_std_, g.nodes, delta),
          detail::denormalised(y.edges, edge_out_mean_, edge_out_std_, g.edges, delta)};
}

NetworkOutput GraphNetworkImpl::targets(const GraphTensors& g, const torch::Tensor& after_nodes,
                                        const torch::Tensor& after_edges) const {
  const bool delta = arch_.output == OutputMode::delta;
  return {detail::normalised(delta ? after_nodes - g.nodes : after_nodes, node_out_mean_, node_out_std_),
          detail::normalised(delta ? after_edges - g.edges : after_edges, edge_out_mean_, edge_out_std_)};
}

ModelParams GraphNetworkImpl::export_params(const std::string& metadata_json) const {
  Architecture arch = arch_;
  arch.batch_norm_folded = true;
  ModelParams p = ModelParams::shaped(arch);
  for (int m = 0; m < kMlpCount; ++m) p.mlps[m] = mlps_[m]->folded();
  p.node_in = {tensor_vector(node_in_mean_), tensor_vector(node_in_std_)};
  p.edge_in = {tensor_vector(edge_in_mean_), tensor_vector(edge_in_std_)};
  p.node_out = {tensor_vector(node_out_mean_), tensor_vector(node_out_std_)};
  p.edge_out = {tensor_vector(edge_out_mean_), tensor_vector(edge_out_std_)};
  p.metadata_json = metadata_json;
  p.validate();
  return p;
}

// ---- FoldedGraphNetwork ----

FoldedGraphNetwork::FoldedGraphNetwork(const ModelParams& params) : arch_(params.arch) {
  params.validate();
  for (int m = 0; m < kMlpCount; ++m) {
    for (const LayerParams& p : params.mlps[m]) {
      mlps_[m].push_back({vector_tensor(p.weight).reshape({p.out, p.in}).t().contiguous(),
                          vector_tensor(p.scale).reshape({p.sets, p.out}),
                          vector_tensor(p.shift).reshape({p.sets, p.out})});
    }
  }
  const FeatureNorm* norms[4] = {&params.node_in, &params.edge_in, &params.node_out, &params.edge_out};
  for (int i = 0; i < 4; ++i) {
    norm_[2 * i] = vector_tensor(norms[i]->mean);
    norm_[2 * i + 1] = vector_tensor(norms[i]->std);
  }
}

torch::Tensor FoldedGraphNetwork::run_mlp(MlpId id, int set, torch::Tensor x) const {
  const std::vector<Layer>& layers = mlps_[id];
  for (std::size_t l = 0; l < layers.size(); ++l) {
    x = torch::addcmul(layers[l].shift[set], x.mm(layers[l].weight_t), layers[l].scale[set]);
    if (l + 1 < layers.size() || arch_.mlps[id].activate_final) x = torch::relu(x);
  }
  return x;
}

NetworkOutput FoldedGraphNetwork::predict(const GraphTensors& g) const {
  torch::NoGradGuard no_grad;
  const NetworkOutput y =
      detail::run_graph_network(arch_, g, detail::normalised(detail::node_inputs(arch_, g), norm_[0], norm_[1]),
                                detail::normalised(g.edges, norm_[2], norm_[3]),
                                [this](MlpId id, int set, torch::Tensor x) { return run_mlp(id, set, std::move(x)); });
  const bool delta = arch_.output == OutputMode::delta;
  return {detail::denormalised(y.nodes, norm_[4], norm_[5], g.nodes, delta),
          detail::denormalised(y.edges, norm_[6], norm_[7], g.edges, delta)};
}

}  // namespace pushgn::train
