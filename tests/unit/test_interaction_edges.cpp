// The edge rule (docs/model.md, "Interaction graph"): the grid against brute force, the pushed
// chain never cut, the complete graph at a large radius, and the predictor on sparse graphs.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "graph/interaction_edges.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/model.hpp"
#include "pushgn/shape.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

// Boxes and cylinders (standing and lying) spread over a square of side `extent`.
Scene spread_scene(int n, double extent, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-0.5 * extent, 0.5 * extent), unit(0, 1), size(0.04, 0.2),
      ang(-3.14159, 3.14159);
  Scene s;
  for (int i = 0; i < n; ++i) {
    Object o;
    o.name = "o" + std::to_string(i);
    const double u = unit(rng);
    if (u < 0.5) {
      o.size = {size(rng), size(rng), size(rng)};
      o.rotation = test::rotation_ypr(ang(rng), 0, 0);
    } else {
      o.shape = ShapeKind::cylinder;
      const double r = 0.5 * size(rng);
      o.size = {2 * r, 2 * r, size(rng)};
      o.rotation = test::rotation_ypr(ang(rng), u < 0.75 ? 0 : 1.5707963, 0);
    }
    o.position = {pos(rng), pos(rng), resting_height(o)};
    s.objects.push_back(o);
  }
  return s;
}

// The rule written the plain way: every pair's footprint gap, O(N^2).
std::set<std::pair<int, int>> brute_force_edges(const Scene& s, const Push& p, const Pusher& pusher, double radius) {
  const int n = static_cast<int>(s.objects.size());
  const Frame frame = push_frame(p);
  std::vector<Footprint> world(n), local(n);
  for (int i = 0; i < n; ++i) {
    world[i] = footprint(s.objects[i]);
    local[i] = footprint(to_frame(frame, s.objects[i]));
  }
  std::vector<std::uint8_t> seed;
  mark_push_seeds(local, pusher, seed);
  std::set<std::pair<int, int>> out;
  for (int r = 0; r < n; ++r) {
    for (int snd = 0; snd < n; ++snd) {
      if (snd != r && (footprint_gap(world[r], world[snd]) <= radius || (seed[r] && seed[snd]))) out.insert({r, snd});
    }
  }
  return out;
}

std::vector<std::pair<int, int>> edges_of(const GraphBatch& b, int g) {
  std::vector<std::pair<int, int>> out;
  const int first = b.node_offset[g];
  for (int k = b.edge_offset[g]; k < b.edge_offset[g + 1]; ++k)
    out.emplace_back(b.receivers[k] - first, b.senders[k] - first);
  return out;
}

TEST(EdgeRule, GridFindsExactlyTheBruteForcePairsInOrder) {
  std::mt19937_64 rng(42);
  const Pusher pusher{0.08, 0.03};
  int cases = 0, cut = 0;
  for (double extent : {0.4, 1.5, 4.0}) {
    for (int n : {1, 2, 5, 12, 40}) {
      for (double radius : {0.01, 0.2, 0.6}) {
        const Scene s = spread_scene(n, extent, rng);
        const Push p = test::random_push(s, rng);
        GraphBatch b;
        append_push_graph(b, s, p, BoxFrames::canonical, pusher, radius);
        const std::vector<std::pair<int, int>> got = edges_of(b, 0);
        const std::set<std::pair<int, int>> want = brute_force_edges(s, p, pusher, radius);
        // The set, and the complete graph's order: receiver-major, senders ascending.
        const std::set<std::pair<int, int>> got_set(got.begin(), got.end());
        EXPECT_EQ(got_set, want) << n << " objects, r " << radius;
        EXPECT_EQ(got.size(), want.size());
        EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
        for (std::size_t k = 0; k < got.size(); ++k) {
          const auto [r, snd] = got[k];
          for (int c = 0; c < kEdgeFeatures; ++c) {
            EXPECT_EQ(b.edges[(b.edge_offset[0] + k) * kEdgeFeatures + c],
                      b.nodes[r * kNodeFeatures + c] - b.nodes[snd * kNodeFeatures + c]);
          }
        }
        ++cases;
        cut += static_cast<int>(want.size()) < n * (n - 1);
      }
    }
  }
  EXPECT_GT(cut, cases / 3);  // the cases do exercise sparse graphs, not only complete ones
}

TEST(EdgeRule, LargeRadiusGivesTheCompleteGraphBitForBit) {
  std::mt19937_64 rng(3);
  const Scene s = spread_scene(9, 1.0, rng);
  const Push p = test::random_push(s, rng);
  GraphBatch complete, rule;
  append_push_graph(complete, s, p, BoxFrames::canonical, {}, 0);
  append_push_graph(rule, s, p, BoxFrames::canonical, {}, 10.0);
  EXPECT_EQ(rule.senders, complete.senders);
  EXPECT_EQ(rule.receivers, complete.receivers);
  EXPECT_EQ(rule.edges, complete.edges);
  EXPECT_EQ(rule.edge_offset, complete.edge_offset);
}

// A row of boxes ahead of the push with gaps narrower than r is joined link by link (the chain the
// target can set moving); a row with wider gaps off the push line, and a far box, get no edges;
// what the pusher meets on its way to e (its corridor) is joined whatever the gap.
TEST(EdgeRule, APushedChainIsNeverCut) {
  Scene s;
  auto box = [&](double x, double y) {
    Object o;
    o.name = "b" + std::to_string(s.objects.size());
    o.size = {0.05, 0.05, 0.05};
    o.position = {x, y, 0.025};
    s.objects.push_back(o);
  };
  for (int i = 0; i < 4; ++i) box(0.15 * i, 0.0);   // 0-3: the target and the row ahead, 10 cm gaps
  for (int i = 0; i < 3; ++i) box(0.30 * i, 0.60);  // 4-6: beside it, 25 cm gaps
  box(3.0, 3.0);                                    // 7: far from everything
  box(-0.10, 0.0);                                  // 8: behind the target, in the corridor
  box(-2.0, 0.0);                                   // 9: on the push line, far behind
  // The push ends at the first box's centre, moving along +x.
  const Push p{{1, 0, 0}, {0, 0, 0.065}};
  GraphBatch b;
  append_push_graph(b, s, p, BoxFrames::given, {0.08, 0.03}, 0.2);
  const std::vector<std::pair<int, int>> got = edges_of(b, 0);
  const std::set<std::pair<int, int>> edges(got.begin(), got.end());
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(edges.count({i, i + 1})) << i;
    EXPECT_TRUE(edges.count({i + 1, i})) << i;
  }
  EXPECT_FALSE(edges.count({1, 3}));  // 25 cm apart, neither driven by the pusher
  for (const auto& [r, snd] : got) {
    for (int lone : {4, 5, 6, 7, 9}) {
      EXPECT_NE(r, lone);
      EXPECT_NE(snd, lone);
    }
  }
  // With r = 1 cm only the seeds stay joined: the target and the box the pusher passes on its way.
  GraphBatch c;
  append_push_graph(c, s, p, BoxFrames::given, {0.08, 0.03}, 0.01);
  const std::vector<std::pair<int, int>> seeds = edges_of(c, 0);
  EXPECT_EQ(seeds, (std::vector<std::pair<int, int>>{{0, 8}, {8, 0}}));
}

TEST(EdgeRule, AfterGraphAndMirrorCopyTheEdges) {
  std::mt19937_64 rng(5);
  const Scene before = spread_scene(12, 1.5, rng);
  Scene after = before;
  for (Object& o : after.objects) o.position[0] += 0.3;  // moved: other gaps, same edges wanted
  const Push p = test::random_push(before, rng);
  GraphBatch b, a;
  append_push_graph(b, before, p, BoxFrames::canonical, {}, 0.2);
  append_push_graph(a, after, p, b, 0);
  EXPECT_EQ(a.senders, b.senders);
  EXPECT_EQ(a.receivers, b.receivers);
  EXPECT_EQ(a.node_axes, b.node_axes);
  EXPECT_LT(b.total_edges(), 12 * 11);
  // Copying from the batch being appended to (the predictor's mirror copy) stays valid.
  append_graph(b, before, p, BoxFrames::canonical, {}, {}, GraphEdges{.copy_from = &b, .copy_graph = 0});
  EXPECT_EQ(edges_of(b, 1), edges_of(b, 0));
  EXPECT_THROW(append_push_graph(a, spread_scene(3, 1, rng), p, b, 0), Error);
  EXPECT_THROW(append_push_graph(a, before, p, b, 7), Error);
}

TEST(EdgeRule, RadiusIsCheckedAndStoredInWholeMillimetres) {
  EXPECT_EQ(edge_radius_mm(0.2, "r"), 200);
  EXPECT_EQ(edge_radius_mm(0, "r"), 0);
  EXPECT_EQ(edge_radius_mm(10, "r"), 10000);
  for (double bad : {-0.1, 10.001, 0.2005, std::nan("")}) EXPECT_THROW(edge_radius_mm(bad, "r"), Error) << bad;
  Scene s;
  s.objects.resize(1);
  GraphBatch b;
  EXPECT_THROW(append_push_graph(b, s, Push{}, BoxFrames::given, {}, -1), Error);
  EXPECT_THROW(append_push_graph(b, s, Push{}, BoxFrames::given, {}, std::nan("")), Error);
}

// A model with the rule: the fast path equals the reference on sparse graphs (nodes without any
// edge included), and with r beyond the scene it equals the same weights on complete graphs.
TEST(EdgeRule, PredictorOnSparseGraphsMatchesTheReference) {
  std::mt19937_64 rng(8);
  for (Aggregation agg : {Aggregation::sum, Aggregation::mean, Aggregation::graph_mean}) {
    Architecture arch = test::small_architecture(16, 3);
    arch.aggregation = agg;
    arch.set_shape_inputs(true);
    arch.edge_radius_mm = 100;
    ModelParams params = ModelParams::random(arch, 4);
    const Model model(params);
    PredictorOptions ref_options;
    ref_options.reference = true;
    Predictor fast(model), reference(model, ref_options);
    const Scene s = spread_scene(20, 3.0, rng);
    std::vector<Push> pushes;
    for (int k = 0; k < 6; ++k) pushes.push_back(test::random_push(s, rng));
    std::vector<Scene> a, b;
    fast.predict(s, pushes, a);
    reference.predict(s, pushes, b);
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
          ASSERT_TRUE(std::isfinite(a[k].objects[i].position[c]));
          EXPECT_NEAR(a[k].objects[i].position[c], b[k].objects[i].position[c], 1e-4);
        }
      }
    }
    params.arch.edge_radius_mm = kMaxEdgeRadiusMm;  // beyond a 3 m scene: complete
    Predictor wide{Model(params)};
    params.arch.edge_radius_mm = 0;
    Predictor complete{Model(params)};
    wide.predict(s, pushes, a);
    complete.predict(s, pushes, b);
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      for (std::size_t i = 0; i < s.objects.size(); ++i) EXPECT_EQ(a[k].objects[i].position, b[k].objects[i].position);
    }
  }
}

}  // namespace
}  // namespace pushgn
