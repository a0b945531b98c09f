// The exported .pgnw (batch norm folded per step) must compute what LibTorch computes in eval mode.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "pushgn/pushgn.hpp"
#include "trainer/torch_model.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train {
namespace {

// `graphs` random graphs of 1-6 objects.
GraphBatch random_graphs(int graphs, std::mt19937_64& rng) {
  GraphBatch b;
  for (int g = 0; g < graphs; ++g) {
    const Scene s = test::random_scene(1 + static_cast<int>(rng() % 6), rng);
    append_push_graph(b, s, test::random_push(s, rng));
  }
  return b;
}

double max_abs(const torch::Tensor& a, const std::vector<float>& b) {
  const torch::Tensor c = a.contiguous();
  return test::max_abs_diff(std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel()), b);
}

// Paper-sized network after a few Adam steps in train mode (so running statistics differ from
// batch statistics), with batch norm affine parameters scattered away from 1 / 0.
GraphNetwork trained_network(std::mt19937_64& rng) {
  Normalisation norm;
  norm.node_in = {std::vector<float>(15, 0.05f), std::vector<float>(15, 0.3f)};
  norm.edge_in = {std::vector<float>(3, 0.0f), std::vector<float>(3, 0.4f)};
  norm.node_out = {std::vector<float>(15, 0.01f), std::vector<float>(15, 1.0f)};
  norm.edge_out = {std::vector<float>(3, 0.0f), std::vector<float>(3, 1.0f)};
  torch::manual_seed(7);
  GraphNetwork net(Architecture::paper(), norm);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(1e-3));
  net->train();
  for (int step = 0; step < 20; ++step) {
    const GraphTensors g = to_tensors(random_graphs(32, rng));
    const NetworkOutput y = net->forward(g);
    const torch::Tensor loss = y.nodes.square().mean() + y.edges.square().mean();
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  torch::NoGradGuard no_grad;
  for (auto& item : net->named_parameters()) {
    if (item.key().find("norm") == std::string::npos) continue;
    if (item.key().find("weight") != std::string::npos) item.value().uniform_(0.5, 1.5);
    if (item.key().find("bias") != std::string::npos) item.value().uniform_(-0.2, 0.2);
  }
  net->eval();
  return net;
}

TEST(TorchExport, ReferenceForwardOnExportedFileMatchesEvalMode) {
  std::mt19937_64 rng(11);
  GraphNetwork net = trained_network(rng);
  const std::string path = (std::filesystem::temp_directory_path() / "pushgn_torch_export.pgnw").string();
  write_weights(path, net->export_params("{\"test\":true}"));
  Predictor predictor(Model::load(path));
  std::filesystem::remove(path);

  const GraphBatch batch = random_graphs(1000, rng);
  GraphPrediction reference;
  predictor.predict_graphs(batch, reference);
  torch::NoGradGuard no_grad;
  const NetworkOutput torch_out = net->predict(to_tensors(batch));
  const double node_diff = max_abs(torch_out.nodes, reference.nodes),
               edge_diff = max_abs(torch_out.edges, reference.edges);
  std::printf("max abs difference, 1000 graphs: nodes %.3g, edges %.3g\n", node_diff, edge_diff);
  EXPECT_LT(node_diff, 1e-4);
  EXPECT_LT(edge_diff, 1e-4);

  // Eval mode differs from train mode (batch statistics): the comparison above is not vacuous.
  net->train();
  const NetworkOutput batch_stats = net->predict(to_tensors(batch));
  EXPECT_GT(max_abs(batch_stats.nodes, reference.nodes), 1e-3);
}

TEST(TorchExport, FoldedNetworkMatchesReferenceForward) {
  std::mt19937_64 rng(12);
  const ModelParams params = ModelParams::random(Architecture::paper(), 5);
  const FoldedGraphNetwork folded(params);
  Predictor predictor{Model(params)};
  const GraphBatch batch = random_graphs(200, rng);
  GraphPrediction reference;
  predictor.predict_graphs(batch, reference);
  const NetworkOutput out = folded.predict(to_tensors(batch));
  EXPECT_LT(max_abs(out.nodes, reference.nodes), 1e-4);
  EXPECT_LT(max_abs(out.edges, reference.edges), 1e-4);
}

TEST(TorchExport, SingleObjectGraphsHaveNoEdges) {
  std::mt19937_64 rng(13);
  GraphBatch batch;
  for (int g = 0; g < 4; ++g) {
    const Scene s = test::random_scene(1, rng);
    append_push_graph(batch, s, test::random_push(s, rng));
  }
  GraphNetwork net = trained_network(rng);
  torch::NoGradGuard no_grad;
  const NetworkOutput out = net->predict(to_tensors(batch));
  EXPECT_EQ(out.nodes.size(0), 4);
  EXPECT_EQ(out.edges.size(0), 0);
  EXPECT_TRUE(torch::isfinite(out.nodes).all().item<bool>());
}

}  // namespace
}  // namespace pushgn::train
