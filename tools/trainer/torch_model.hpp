// The network of docs/model.md in LibTorch: a trainable module and an inference module.
//
// Two classes share one forward pass (encode, S process steps, decode; see graph_network_flow.hpp):
//
//   GraphNetwork        trainable. Every MLP layer is Linear (+ BatchNorm1d on hidden layers). The
//                       core's Linear weights are shared by all process steps, but each step has its
//                       own BatchNorm1d (statistics and affine), as docs/model.md requires.
//                       export_params() folds batch norm per step into ModelParams scale/shift,
//                       ready for write_weights().
//   FoldedGraphNetwork  inference only, built from ModelParams (e.g. a loaded .pgnw): every layer is
//                       y = act(scale[set] * (x W^T) + shift[set]), exactly the runtime's reference
//                       forward, as torch operations. This is the LibTorch benchmark peer:
//
//     pushgn::train::FoldedGraphNetwork peer(pushgn::Model::load("w.pgnw").params());
//     torch::Tensor nodes = peer.predict(pushgn::train::to_tensors(batch)).nodes;  // [n x 15]
//
// Both predict() functions return what Predictor::predict_graphs returns: denormalised absolute
// push-frame features (delta outputs already added to the inputs), rotations not yet projected.
// Tensors are float32 on the CPU; indices int64. Nothing here is used by the runtime library.
#pragma once

#include <torch/torch.h>

#include <array>
#include <vector>

#include "pushgn/graph.hpp"
#include "pushgn/model.hpp"
#include "trainer/normalisation.hpp"
#include "trainer/push_batch.hpp"

namespace pushgn::train {

// A GraphBatch as tensors: raw (unnormalised) features and the index arrays the forward pass needs.
struct GraphTensors {
  torch::Tensor nodes;       // [n x 15] float
  torch::Tensor edges;       // [m x 3] float
  torch::Tensor senders;     // [m] int64, batch-global node index
  torch::Tensor receivers;   // [m] int64
  torch::Tensor node_graph;  // [n] int64, graph of each node
  torch::Tensor edge_graph;  // [m] int64, graph of each edge
  torch::Tensor pushers;     // [graphs x 2] float: each graph's pusher width, depth (m)
  torch::Tensor shapes;      // [n x 2] float: shape one-hot; undefined: every node a box
  torch::Tensor materials;   // [n x 4] float: material columns
  std::int64_t graphs = 0;
};

namespace detail {
// The node input rows a model reads: the schema's groups of g side by side (docs/model.md, "Node inputs").
torch::Tensor node_inputs(const Architecture& arch, const GraphTensors& g);
}  // namespace detail

// Copies a GraphBatch into tensors.
GraphTensors to_tensors(const GraphBatch& batch);

// A training batch as tensors: the graphs before the push and the raw features after (targets).
struct TrainingBatch {
  GraphTensors input;         // scene before the push, raw features
  torch::Tensor after_nodes;  // [n x 15] raw features of the scene after, same frame and order
  torch::Tensor after_edges;  // [m x 3]
};

// Copies a PushBatch into tensors.
TrainingBatch to_tensors(const PushBatch& batch);

// The network's outputs before denormalisation (what the loss compares with normalised targets).
struct NetworkOutput {
  torch::Tensor nodes;  // [n x node_out]
  torch::Tensor edges;  // [m x edge_out]
};

// One trainable MLP: shared Linear layers; BatchNorm1d after every hidden layer, `sets` of them.
class MlpImpl : public torch::nn::Module {
 public:
  // `sets`: normalisation sets (process steps for core MLPs, else 1).
  MlpImpl(const MlpSpec& spec, int sets, bool batch_norm);
  // Applies the MLP with normalisation set `set`.
  torch::Tensor forward(torch::Tensor x, int set);
  // The layers with batch norm folded per set (eval-mode statistics).
  std::vector<LayerParams> folded() const;

 private:
  MlpSpec spec_;
  int sets_;
  std::vector<torch::nn::Linear> linear_;
  std::vector<std::vector<torch::nn::BatchNorm1d>> norm_;  // [hidden layer][set]
};
TORCH_MODULE(Mlp);

// The trainable network (see the file comment).
class GraphNetworkImpl : public torch::nn::Module {
 public:
  // Builds the modules for `arch` (validated); `norm` is stored as buffers and exported.
  GraphNetworkImpl(const Architecture& arch, const Normalisation& norm);
  // Normalised decoder outputs for raw inputs; batch statistics in train(), running ones in eval().
  NetworkOutput forward(const GraphTensors& graph);
  // Denormalised absolute features, as Predictor::predict_graphs (uses the current mode).
  NetworkOutput predict(const GraphTensors& graph);
  // The training targets of docs/model.md: (after - before in delta mode, else after), normalised
  // with the output normalisation; `after_*` are the raw features of the scene after the push.
  NetworkOutput targets(const GraphTensors& graph, const torch::Tensor& after_nodes,
                        const torch::Tensor& after_edges) const;
  // All parameters with batch norm folded per step, and `metadata_json`; validated.
  ModelParams export_params(const std::string& metadata_json) const;

  const Architecture& architecture() const { return arch_; }

 private:
  Architecture arch_;
  std::vector<Mlp> mlps_;  // [kMlpCount]
  torch::Tensor node_in_mean_, node_in_std_, edge_in_mean_, edge_in_std_;
  torch::Tensor node_out_mean_, node_out_std_, edge_out_mean_, edge_out_std_;
};
TORCH_MODULE(GraphNetwork);

// Inference from folded parameters (see the file comment). Runs without autograd.
class FoldedGraphNetwork {
 public:
  // Copies the parameters (validated) into tensors.
  explicit FoldedGraphNetwork(const ModelParams& params);
  // Denormalised absolute features, identical in meaning to Predictor::predict_graphs.
  NetworkOutput predict(const GraphTensors& graph) const;

 private:
  struct Layer {
    torch::Tensor weight_t;  // [in x out], W transposed for x.mm()
    torch::Tensor scale;     // [sets x out]
    torch::Tensor shift;     // [sets x out]
  };
  Architecture arch_;
  std::array<std::vector<Layer>, kMlpCount> mlps_;
  std::array<torch::Tensor, 8> norm_;  // node_in mean/std, edge_in, node_out, edge_out

  torch::Tensor run_mlp(MlpId id, int set, torch::Tensor x) const;
};

}  // namespace pushgn::train
