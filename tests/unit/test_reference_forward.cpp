// The reference forward pass on a model small enough to compute by hand.
#include <gtest/gtest.h>

#include "model/reference_forward.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

// Width-1 model whose node latent is t_x, whose edge latent is relu(edge_x) and whose node
// update is the sum of incoming edges; step 1 halves the node update through its own scale.
ModelParams hand_model() {
  Architecture a = test::small_architecture(1, 2);
  ModelParams p = ModelParams::shaped(a);
  for (auto& mlp : p.mlps) {
    for (LayerParams& l : mlp) std::fill(l.weight.begin(), l.weight.end(), 0.0f);
  }
  p.mlps[kEncoderNode][0].weight[0] = 1;  // picks normalised t_x
  p.mlps[kEncoderNode][1].weight[0] = 1;
  p.mlps[kEncoderEdge][0].weight[0] = 1;  // picks edge_x
  p.mlps[kEncoderEdge][1].weight[0] = 1;
  p.mlps[kCoreEdge][0].weight[0] = 1;  // [e, v_s, v_r, u] -> e
  p.mlps[kCoreEdge][1].weight[0] = 1;
  p.mlps[kCoreNode][0].weight[1] = 1;  // [v, sum e, u] -> sum e
  p.mlps[kCoreNode][1].weight[0] = 1;
  p.mlps[kCoreNode][1].scale[1] = 0.5f;  // step 1 only
  p.mlps[kDecoderNode][0].weight[0] = 1;
  p.mlps[kDecoderNode][1].weight[0] = 1;  // output feature 0 = v
  p.node_out.std[0] = 2.0f;
  p.node_out.mean[0] = 0.1f;
  p.validate();
  return p;
}

// Sum aggregation, and mean: the node update then sees the mean of its incoming edges, E_r / 2
// with two senders.
TEST(ReferenceForward, HandComputedModel) {
  // Push along +x ending at the origin: push-frame x equals world x.
  Scene s;
  for (double x : {0.1, 0.3, 0.6}) {
    Object o;
    o.position = {x, 0.05 * x, 0.065};
    o.size = {0.1, 0.1, 0.1};
    s.objects.push_back(o);
  }
  const Push push{{1, 0, 0}, {0, 0, 0.065}};
  const GraphBatch b = build_push_graphs(s, std::span(&push, 1));
  for (const Aggregation aggregation : {Aggregation::sum, Aggregation::mean}) {
    ModelParams p = hand_model();
    p.arch.aggregation = aggregation;
    const double senders = aggregation == Aggregation::mean ? 2.0 : 1.0;  // what a pooled sum is divided by
    GraphPrediction out;
    detail::reference_forward(p, b, out);
    for (int r = 0; r < 3; ++r) {
      const double xr = s.objects[r].position[0];
      double incoming = 0;  // E_r = sum over senders of relu(x_r - x_s)
      for (int snd = 0; snd < 3; ++snd) {
        if (snd != r) incoming += std::max(0.0, xr - s.objects[snd].position[0]);
      }
      incoming /= senders;
      // v0 = x_r; step 0: v1 = x_r + E_r, e1 = 2e; step 1: v2 = v1 + 0.5 * 2 E_r.
      const double v2 = xr + 2 * incoming;
      EXPECT_NEAR(out.nodes[r * kNodeFeatures + 0], xr + 2.0 * v2 + 0.1, 1e-6) << "node " << r;
      // Every other feature: zero change (delta mode).
      for (int k = 1; k < kNodeFeatures; ++k)
        EXPECT_NEAR(out.nodes[r * kNodeFeatures + k], b.nodes[r * kNodeFeatures + k], 1e-6);
    }
    // Edge outputs: zero change.
    EXPECT_LT(test::max_abs_diff(out.edges, b.edges), 1e-6);
  }
}

TEST(ReferenceForward, AbsoluteModeDoesNotAddInput) {
  ModelParams p = hand_model();
  p.arch.output = OutputMode::absolute;
  Scene s;
  Object o;
  o.position = {0.2, 0, 0.065};
  o.size = {0.1, 0.1, 0.1};
  s.objects.push_back(o);
  const Push push{{1, 0, 0}, {0, 0, 0.065}};
  GraphPrediction out;
  detail::reference_forward(p, build_push_graphs(s, std::span(&push, 1)), out);
  EXPECT_NEAR(out.nodes[0], 2.0 * 0.2 + 0.1, 1e-6);  // single node: no edges, v2 = x
  EXPECT_NEAR(out.nodes[1], 0.0, 1e-6);
  EXPECT_TRUE(out.edges.empty());
}

TEST(ReferenceForward, GraphsInABatchAreIndependent) {
  std::mt19937_64 rng(4);
  const ModelParams p = ModelParams::random(Architecture::paper(), 9);
  GraphBatch batch;
  std::vector<GraphBatch> singles;
  for (int n : {1, 4, 2, 6, 3}) {
    const Scene s = test::random_scene(n, rng);
    const Push push = test::random_push(s, rng);
    append_push_graph(batch, s, push);
    singles.push_back(build_push_graphs(s, std::span(&push, 1)));
  }
  GraphPrediction all;
  detail::reference_forward(p, batch, all);
  for (std::size_t g = 0; g < singles.size(); ++g) {
    GraphPrediction one;
    detail::reference_forward(p, singles[g], one);
    for (std::size_t i = 0; i < one.nodes.size(); ++i) {
      EXPECT_NEAR(all.nodes[batch.node_offset[g] * kNodeFeatures + i], one.nodes[i],
                  1e-4 * (1 + std::abs(one.nodes[i])));
    }
  }
}

}  // namespace
}  // namespace pushgn
