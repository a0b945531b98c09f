// The native trainer against LibTorch autograd: the same weights and batch give the same loss,
// gradients (every parameter, batch norm and the 10 shared process steps included), running
// statistics and exported model.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>

#include "trainer/loss.hpp"
#include "trainer/native/eigen_dense.hpp"
#include "trainer/native/kernel_dense.hpp"
#include "trainer/native/network.hpp"
#include "trainer/native_test_support.hpp"
#include "trainer/torch_loss.hpp"
#include "trainer/torch_model.hpp"
#include "trainer/torch_parameter_map.hpp"
#include "trainer/trainer.hpp"

namespace pushgn::train::native {
namespace {

using test::native_batch;

// Torch's parameters (jittered, so that batch-norm scales and offsets are generic) into `net`.
template <class T>
void copy_from_torch(Network<T>& net, GraphNetwork& torch_net) {
  torch::NoGradGuard no_grad;
  for_each_parameter(net, torch_net, [&](const std::string&, torch::Tensor t, std::size_t offset) {
    t.add_(torch::rand_like(t).sub_(0.5).mul_(0.4));
    const torch::Tensor c = t.to(torch::kFloat64).contiguous();
    for (std::int64_t i = 0; i < c.numel(); ++i) net.parameters()[offset + i] = T(c.data_ptr<double>()[i]);
  });
}

TrainingBatch as_double(const TrainingBatch& b) {
  TrainingBatch d = b;
  d.input.nodes = b.input.nodes.to(torch::kFloat64);
  d.input.edges = b.input.edges.to(torch::kFloat64);
  d.input.pushers = b.input.pushers.to(torch::kFloat64);
  d.input.shapes = b.input.shapes.to(torch::kFloat64);
  d.input.materials = b.input.materials.to(torch::kFloat64);
  d.after_nodes = b.after_nodes.to(torch::kFloat64);
  d.after_edges = b.after_edges.to(torch::kFloat64);
  return d;
}

// The torch trainer's loss (torch_loss.hpp) of the network's output on a batch.
torch::Tensor torch_loss(GraphNetwork& net, const TrainingBatch& b) {
  return loss_of(net->forward(b.input), net->targets(b.input, b.after_nodes, b.after_edges));
}

// The tensor form of the loss is SquaredErrorLoss: the node features but the size, all edge
// features, each term's mean; no edge term without edges.
TEST(Loss, TorchFormIsTheDefinition) {
  torch::manual_seed(5);
  for (std::int64_t edges : {0, 7}) {
    const NetworkOutput y{torch::randn({5, kNodeFeatures}, torch::kFloat64),
                          torch::randn({edges, kEdgeFeatures}, torch::kFloat64)};
    const NetworkOutput t{torch::randn({5, kNodeFeatures}, torch::kFloat64),
                          torch::randn({edges, kEdgeFeatures}, torch::kFloat64)};
    SquaredErrorLoss loss(5, edges);
    const torch::Tensor dn = y.nodes - t.nodes, de = y.edges - t.edges;
    for (std::int64_t r = 0; r < 5; ++r) {
      for (int c = 0; c < kLossNodeFeatures; ++c) loss.add_node(dn[r][c].item<double>());
    }
    for (std::int64_t r = 0; r < edges; ++r) {
      for (int c = 0; c < kEdgeFeatures; ++c) loss.add_edge(de[r][c].item<double>());
    }
    EXPECT_NEAR(loss_of(y, t).item<double>(), loss.value(), 1e-12) << edges << " edges";
  }
}

// A parameter's gradient; parameters the batch does not reach (edge MLPs without edges) have none.
torch::Tensor grad_of(const torch::Tensor& p) {
  return p.grad().defined() ? p.grad().to(torch::kFloat64) : torch::zeros_like(p, torch::kFloat64);
}

struct Case {
  std::vector<int> objects;
  bool fp64;
  bool pushers = false;         // a model with pusher inputs, each push its own pusher
  bool mean = false;            // mean aggregation (graph_mean with `graph_mean`)
  bool plain = false;           // no residual connections
  bool shape_material = false;  // shape and material inputs (cylinders, told and unknown material)
  bool graph_mean = false;      // graph_mean aggregation: sums to receivers, means to the graph
};

// fp64: the reference path (EigenDense<double>); fp32: the fast path (KernelDense).
class NativeAgainstTorch : public ::testing::TestWithParam<Case> {};

TEST_P(NativeAgainstTorch, LossGradientsAndRunningStatistics) {
  const Case c = GetParam();
  torch::manual_seed(21);
  Normalisation norm;
  PushBatch batch = native_batch(c.objects, 22, &norm, c.pushers);
  if (c.shape_material) test::add_shapes_and_material(batch, norm, 23);
  Architecture arch = canonical_paper();
  arch.set_pusher_inputs(c.pushers);
  arch.set_shape_inputs(c.shape_material);
  arch.set_material_inputs(c.shape_material);
  if (c.mean) arch.aggregation = Aggregation::mean;
  if (c.graph_mean) arch.aggregation = Aggregation::graph_mean;
  if (c.plain) arch.residual = false;
  GraphNetwork torch_net(arch, norm);
  torch_net->train();
  std::unique_ptr<Network<double>> net64;
  std::unique_ptr<Network<float>> net32;
  if (c.fp64) {
    net64 = std::make_unique<Network<double>>(arch, norm, std::make_unique<EigenDense<double>>());
    copy_from_torch(*net64, torch_net);
  } else {
    net32 = std::make_unique<Network<float>>(arch, norm, std::make_unique<KernelDense>(2));
    copy_from_torch(*net32, torch_net);
  }
  // Torch computes in fp64 in both cases: the exact gradients of the (fp32) weights. Torch's own
  // fp32 autograd is no oracle at 2e-3: on the 10-box batch its gradients are 2-4e-3 (relative L2)
  // from the exact ones, where the native fp32 path is within 1e-5 (docs/training.md).
  torch_net->to(torch::kFloat64);
  const TrainingBatch tb = as_double(to_tensors(batch));
  const torch::Tensor loss = torch_loss(torch_net, tb);
  loss.backward();
  const double native_loss = c.fp64 ? net64->train_step(batch) : net32->train_step(batch);
  const double tolerance = c.fp64 ? 1e-4 : 2e-3;
  EXPECT_NEAR(native_loss, loss.item<double>(), tolerance * loss.item<double>());

  auto native_grad = [&](std::size_t i) { return c.fp64 ? net64->gradients()[i] : double(net32->gradients()[i]); };
  double overall = 0;
  for (const auto& p : torch_net->parameters()) overall = std::max(overall, grad_of(p).norm().item<double>());
  double worst_relative = 0;
  ASSERT_GT(overall, 0);
  std::size_t arrays = 0;
  auto compare = [&](const std::string& name, torch::Tensor t, std::size_t offset) {
    const torch::Tensor g = grad_of(t).contiguous();
    const double* gp = g.data_ptr<double>();
    // Relative error of the array in the L2 norm; an array without a gradient to speak of (a
    // bias before a batch norm: zero up to rounding) relative to the largest array's norm.
    double norm = 0, diff = 0;
    for (std::int64_t i = 0; i < g.numel(); ++i) {
      norm += gp[i] * gp[i];
      diff += (native_grad(offset + i) - gp[i]) * (native_grad(offset + i) - gp[i]);
    }
    norm = std::sqrt(norm);
    diff = std::sqrt(diff);
    const double ref = norm > 1e-6 * overall ? norm : overall;
    EXPECT_LE(diff / ref, tolerance) << name << " (gradient norm " << norm << ")";
    worst_relative = std::max(worst_relative, diff / ref);
    ++arrays;
  };
  if (c.fp64) {
    for_each_parameter(*net64, torch_net, compare);
  } else {
    for_each_parameter(*net32, torch_net, compare);
  }
  EXPECT_GT(arrays, 30u);
  std::printf("largest relative gradient error over %zu arrays: %.2e\n", arrays, worst_relative);

  // Running statistics after one training step, and the folded export.
  const ModelParams want = torch_net->export_params("{}");
  const ModelParams got = c.fp64 ? net64->export_params("{}") : net32->export_params("{}");
  for (int m = 0; m < kMlpCount; ++m) {
    for (std::size_t l = 0; l < want.mlps[m].size(); ++l) {
      const LayerParams &a = got.mlps[m][l], &b = want.mlps[m][l];
      ASSERT_EQ(a.scale.size(), b.scale.size());
      for (std::size_t i = 0; i < a.scale.size(); ++i) {
        ASSERT_NEAR(a.scale[i], b.scale[i], 1e-4 * std::abs(b.scale[i]) + 1e-6) << module_name(m) << " " << l;
        ASSERT_NEAR(a.shift[i], b.shift[i], 1e-4 * std::abs(b.shift[i]) + 1e-5) << module_name(m) << " " << l;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Batches, NativeAgainstTorch,
                         ::testing::Values(Case{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, true},
                                           Case{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, false},
                                           Case{{1, 1, 1, 1}, true},  // N = 1: no edges at all
                                           Case{{5, 1, 3, 2, 4, 3}, false}, Case{{5, 1, 3, 2, 4, 3, 10}, true, true},
                                           Case{{5, 1, 3, 2, 4, 3, 10}, false, true},
                                           // Mean aggregation. Not fp32 on the 1-10 batch: with these
                                           // jittered weights one batch-norm offset of the edge MLP is
                                           // ill-conditioned there (4e-3 in fp32, mean or sum alike:
                                           // torch seed 23 shows it for sum), exact in fp64 (1e-14).
                                           Case{{5, 1, 3, 2, 4, 3, 10}, true, false, true},
                                           Case{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, true, false, true},
                                           Case{{5, 1, 3, 2, 4, 3, 10}, false, false, true},
                                           // Without residual connections.
                                           Case{{5, 1, 3, 2, 4, 3, 10}, true, false, false, true},
                                           Case{{5, 1, 3, 2, 4, 3, 10}, true, false, true, true},
                                           // Shape and material inputs, with the pusher's. Not fp32 on
                                           // the 1-10 batch: there the step-7 batch-norm offsets of
                                           // core.node are off by up to 7e-3 in fp32 (ill-conditioned,
                                           // as for mean above), exact in fp64.
                                           Case{{5, 1, 3, 2, 4, 3, 10}, true, true, false, false, true},
                                           Case{{3, 2, 4, 1, 5, 2}, false, true, false, false, true},
                                           // graph_mean aggregation.
                                           Case{{5, 1, 3, 2, 4, 3, 10}, true, false, false, false, false, true},
                                           Case{{5, 1, 3, 2, 4, 3, 10}, false, false, false, false, false, true}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.fp64 ? "fp64" : "fp32") + (i.param.pushers ? "_pusher" : "") +
                                  (i.param.mean ? "_mean" : "") + (i.param.plain ? "_plain" : "") +
                                  (i.param.shape_material ? "_shape_material" : "") +
                                  (i.param.graph_mean ? "_graph_mean" : "") + "_" + std::to_string(i.index);
                         });

}  // namespace
}  // namespace pushgn::train::native
