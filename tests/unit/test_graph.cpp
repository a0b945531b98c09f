// Graph building: sizes, edge order, features, mixed batches.
#include <gtest/gtest.h>

#include "pushgn/geometry.hpp"
#include "pushgn/graph.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

TEST(Graph, CompleteGraphForEverySize) {
  std::mt19937_64 rng(1);
  for (int n = 1; n <= 6; ++n) {
    const Scene s = test::random_scene(n, rng);
    const Push p = test::random_push(s, rng);
    const GraphBatch b = build_push_graphs(s, std::span(&p, 1));
    ASSERT_EQ(b.graphs(), 1);
    EXPECT_EQ(b.total_nodes(), n);
    EXPECT_EQ(b.total_edges(), n * (n - 1));
    EXPECT_EQ(b.nodes.size(), std::size_t(n) * kNodeFeatures);
    EXPECT_EQ(b.edges.size(), std::size_t(n) * (n - 1) * kEdgeFeatures);
    const Frame f = push_frame(p);
    // Node features are the push-frame objects.
    for (int i = 0; i < n; ++i) {
      float want[kNodeFeatures];
      object_features(to_frame(f, s.objects[i]), want);
      for (int k = 0; k < kNodeFeatures; ++k) EXPECT_FLOAT_EQ(b.nodes[i * kNodeFeatures + k], want[k]);
    }
    // Receiver-major order, no self-loops, feature = t_receiver - t_sender.
    int k = 0;
    for (int r = 0; r < n; ++r) {
      for (int snd = 0; snd < n; ++snd) {
        if (snd == r) continue;
        EXPECT_EQ(b.receivers[k], r);
        EXPECT_EQ(b.senders[k], snd);
        for (int c = 0; c < 3; ++c) {
          EXPECT_FLOAT_EQ(b.edges[k * 3 + c], b.nodes[r * kNodeFeatures + c] - b.nodes[snd * kNodeFeatures + c]);
        }
        ++k;
      }
    }
  }
}

TEST(Graph, MixedBatchOffsets) {
  std::mt19937_64 rng(2);
  GraphBatch b;
  const int sizes[] = {3, 1, 5, 2};
  int nodes = 0, edges = 0;
  for (int n : sizes) {
    const Scene s = test::random_scene(n, rng);
    append_push_graph(b, s, test::random_push(s, rng));
    nodes += n;
    edges += n * (n - 1);
  }
  ASSERT_EQ(b.graphs(), 4);
  EXPECT_EQ(b.total_nodes(), nodes);
  EXPECT_EQ(b.total_edges(), edges);
  for (int g = 0; g < b.graphs(); ++g) {
    for (int k = b.edge_offset[g]; k < b.edge_offset[g + 1]; ++k) {
      EXPECT_GE(b.senders[k], b.node_offset[g]);
      EXPECT_LT(b.senders[k], b.node_offset[g + 1]);
      EXPECT_GE(b.receivers[k], b.node_offset[g]);
      EXPECT_LT(b.receivers[k], b.node_offset[g + 1]);
    }
  }
  b.clear();
  EXPECT_EQ(b.graphs(), 0);
  EXPECT_EQ(b.total_nodes(), 0);
}

TEST(Graph, FeaturesRoundTrip) {
  std::mt19937_64 rng(3);
  const Scene s = test::random_scene(1, rng);
  float f[kNodeFeatures];
  object_features(s.objects[0], f);
  const Object o = object_from_features(f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(o.position[i], s.objects[0].position[i], 1e-6);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(o.rotation[i], s.objects[0].rotation[i], 1e-6);
}

TEST(Graph, EmptySceneIsAnError) {
  GraphBatch b;
  EXPECT_THROW(append_push_graph(b, Scene{}, Push{}), Error);
  EXPECT_EQ(b.graphs(), 0);
}

TEST(Graph, AbsurdObjectCountsAreNamedNotBuilt) {
  // 3,000 boxes once ran for a minute and grew to 9 GiB: the complete graph is quadratic.
  Scene s;
  Object box;
  box.size = {0.1, 0.1, 0.1};
  box.position = {0, 0, 0.05};
  s.objects.assign(kMaxObjects, box);
  GraphBatch b;
  append_push_graph(b, s, Push{{1, 0, 0}, {0, 0, 0.065}});
  EXPECT_EQ(b.total_edges(), kMaxObjects * (kMaxObjects - 1));
  s.objects.assign(3000, box);
  b.clear();
  try {
    append_push_graph(b, s, Push{{1, 0, 0}, {0, 0, 0.065}});
    FAIL() << "3000 objects accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3000 objects"), std::string::npos) << e.what();
  }
  EXPECT_EQ(b.graphs(), 0);
  EXPECT_TRUE(b.nodes.empty());
  Predictor p(Model(ModelParams::random(test::small_architecture(4, 1), 1)));
  std::vector<Scene> out;
  const Push push{{1, 0, 0}, {0, 0, 0.065}};
  EXPECT_THROW(p.predict(s, std::span(&push, 1), out), Error);
}

}  // namespace
}  // namespace pushgn
