// PushGraphs: the feature normalisation (the std floor keeps solver jitter from being blown up to
// unit variance, constant features get std 1, features that vary more keep their own std) and the
// mirror augmentation (checked against mirroring the scene itself in world coordinates).
#include <gtest/gtest.h>

#include <cmath>

#include "trainer/push_graphs.hpp"
#include "trainer/synthetic_pushes.hpp"
#include "trainer/torch_model.hpp"
#include "unit/test_support.hpp"

namespace pushgn::train {
namespace {

constexpr int kZ = 2;             // node feature: position z
constexpr int kSizeX = 12;        // node feature: box size x (never changes)
constexpr double kJitter = 2e-5;  // metres, the size of MuJoCo's contact jitter in box heights

// Synthetic pushes whose after-push heights jitter by +-kJitter (the synthetic physics keeps them exact).
PushGraphs jittered_pushes() {
  PushGraphs g;
  int k = 0;
  for (PushRecord r : test::synthetic_pushes(40, 10, 5)) {
    for (Object& o : r.after.objects) o.position[2] += (k++ % 2 ? kJitter : -kJitter);
    g.add(r);
  }
  return g;
}

TEST(PushGraphsNormalisation, FloorsJitterKeepsRealVariationAndConstants) {
  const PushGraphs g = jittered_pushes();
  const Normalisation floored = g.normalisation(OutputMode::delta, 1e-3);
  const Normalisation raw = g.normalisation(OutputMode::delta, 0);

  EXPECT_NEAR(raw.node_out.std[kZ], kJitter, 0.1 * kJitter);  // the jitter's own std without a floor
  EXPECT_FLOAT_EQ(floored.node_out.std[kZ], 1e-3f);           // the floor with one
  EXPECT_FLOAT_EQ(floored.node_out.std[kSizeX], 1.0f);        // size deltas are always 0: std 1
  EXPECT_FLOAT_EQ(raw.node_out.std[kSizeX], 1.0f);
  for (int c : {0, 1}) {  // x, y deltas vary by centimetres: the floor leaves them alone
    EXPECT_GT(raw.node_out.std[c], 1e-2f);
    EXPECT_FLOAT_EQ(floored.node_out.std[c], raw.node_out.std[c]);
  }
  // Input positions vary by decimetres and are not touched either.
  EXPECT_FLOAT_EQ(floored.node_in.std[0], raw.node_in.std[0]);
}

TEST(PushGraphsMirror, MatchesMirroringTheSceneItself) {
  PushGraphs original, mirrored;
  const std::vector<PushRecord> records = test::synthetic_pushes(6, 4, 11);
  for (const PushRecord& r : records) {
    original.add(r);
    PushRecord m = r;
    m.before = test::mirrored_scene(r.before, r.push);
    m.after = test::mirrored_scene(r.after, r.push);
    mirrored.add(m);
  }
  std::vector<std::int64_t> all(records.size());
  std::vector<std::uint8_t> flags(records.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i] = static_cast<std::int64_t>(i);
    flags[i] = i % 2;
  }
  const TrainingBatch plain = to_tensors(original.batch(all)), augmented = to_tensors(original.batch(all, flags));
  const TrainingBatch reference = to_tensors(mirrored.batch(all));
  auto rows_of = [](const TrainingBatch& b, std::int64_t first, std::int64_t count, bool edges, bool after) {
    const torch::Tensor& t = edges ? (after ? b.after_edges : b.input.edges) : (after ? b.after_nodes : b.input.nodes);
    return t.narrow(0, first, count);
  };
  std::int64_t node = 0, edge = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::int64_t n = original.objects(static_cast<std::int64_t>(i)), m = n * (n - 1);
    const TrainingBatch& want = flags[i] ? reference : plain;
    for (bool edges : {false, true}) {
      for (bool after : {false, true}) {
        const std::int64_t first = edges ? edge : node, count = edges ? m : n;
        EXPECT_TRUE(torch::allclose(rows_of(augmented, first, count, edges, after),
                                    rows_of(want, first, count, edges, after), 1e-5, 1e-6))
            << "push " << i << (edges ? " edges" : " nodes") << (after ? " after" : " before");
      }
    }
    node += n;
    edge += m;
  }
  EXPECT_THROW(original.batch(all, std::span(flags).first(1)), Error);
}

// A box with a square footprint turning from 44 to 46 degrees to the push crosses the canonical
// tie at 45: alone, the scene after would be relabelled by a quarter turn. The targets must keep
// the relabelling of the scene before, so the rotation change stays the 2 degrees it is.
TEST(PushGraphsCanonicalFrames, TargetsKeepTheRelabellingOfTheSceneBefore) {
  auto box_at = [](double degrees) {
    const double a = degrees * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a);
    Object o;
    o.position = {0.1, 0.0, 0.025};
    o.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
    o.size = {0.1, 0.1, 0.05};
    return o;
  };
  PushRecord r;
  r.before.objects = {box_at(44)};
  r.after.objects = {box_at(46)};
  r.push = {{1, 0, 0}, {0.03, 0.0, 0.065}};
  PushGraphs g(BoxFrames::canonical);
  g.add(r);
  const TrainingBatch b = to_tensors(g.range(0, 1));
  const float* x = b.input.nodes.data_ptr<float>();
  const float* y = b.after_nodes.data_ptr<float>();
  GraphBatch before, after_alone;
  append_push_graph(before, r.before, r.push, BoxFrames::canonical);
  append_push_graph(after_alone, r.after, r.push, BoxFrames::canonical);
  double change = 0, alone = 0;
  for (int c = 0; c < kNodeFeatures; ++c) EXPECT_EQ(x[c], before.nodes[c]) << "input feature " << c;
  for (int c = 3; c < 12; ++c) {
    change = std::max(change, std::abs(double(y[c]) - double(x[c])));
    alone = std::max(alone, std::abs(double(after_alone.nodes[c]) - double(x[c])));
  }
  EXPECT_LT(change, 0.04);  // 2 degrees: |cos 46 - cos 44| ~ 0.025
  EXPECT_GT(alone, 0.5);    // the quarter turn the targets must not contain
}

// With an edge rule the training graphs have the runtime's edges (append_push_graph with the
// radius), and the targets keep the edges of the scene before the push: after-edge features are
// the after-push positions' differences along the same edges.
TEST(PushGraphs, EdgeRuleGraphsKeepTheBeforeEdgesForTheTargets) {
  const double radius = 0.05;
  PushGraphs g(BoxFrames::canonical, radius);
  std::vector<PushRecord> records = test::synthetic_pushes(20, 10, 5);
  for (const PushRecord& r : records) g.add(r);
  std::int64_t sparse = 0, complete = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const PushBatch b = g.range(i, 1);
    GraphBatch runtime;
    append_push_graph(runtime, records[i].before, records[i].push, BoxFrames::canonical, {}, radius);
    EXPECT_EQ(b.senders, runtime.senders);
    EXPECT_EQ(b.receivers, runtime.receivers);
    for (std::size_t k = 0; k < b.senders.size(); ++k) {
      for (int c = 0; c < kEdgeFeatures; ++c) {
        EXPECT_EQ(b.after_edges[k * kEdgeFeatures + c],
                  b.after_nodes[b.receivers[k] * kNodeFeatures + c] - b.after_nodes[b.senders[k] * kNodeFeatures + c]);
      }
    }
    const std::int64_t n = g.objects(i);
    sparse += static_cast<std::int64_t>(b.senders.size());
    complete += n * (n - 1);
  }
  EXPECT_LT(sparse, complete);  // the rule did cut edges in these scenes
}

// Material dropout (docs/model.md, "Material inputs"): told where the probability is 0, the prior
// where it is 1, a fixed choice per (seed, push, object, quantity) in between.
TEST(PushGraphs, MaterialDropoutHidesKnownValuesBehindThePrior) {
  PushGraphs g(BoxFrames::canonical);
  for (int k = 0; k < 40; ++k) {
    PushRecord r;
    r.scene_id = k;
    Object o{"b", {0.4, 0.0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}};
    o.friction = 0.3;
    o.mass = 2.0;
    r.before.objects = {o, o};
    r.before.objects[1].position = {0.6, 0.1, 0.05};
    r.after = r.before;
    r.push = {{1, 0, 0}, {0.35, 0, 0.065}};
    g.add(r);
  }
  std::vector<std::int64_t> all(40);
  for (int k = 0; k < 40; ++k) all[k] = k;
  const PushBatch told = g.batch(all);
  Object unknown{"b", {0.4, 0.0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}};
  float prior[kMaterialFeatures];
  material_features(unknown, prior);
  for (std::size_t i = 0; i < told.materials.size(); i += kMaterialFeatures) {
    EXPECT_FLOAT_EQ(told.materials[i], std::log(0.3f));
    EXPECT_EQ(told.materials[i + 1], 1.0f);
    EXPECT_EQ(told.materials[i + 3], 1.0f);
  }
  const PushBatch hidden = g.batch(all, {}, {1.0, 5});
  for (std::size_t i = 0; i < hidden.materials.size(); i += kMaterialFeatures) {
    for (int c = 0; c < kMaterialFeatures; ++c) EXPECT_EQ(hidden.materials[i + c], prior[c]);
  }
  const PushBatch some = g.batch(all, {}, {0.3, 5});
  EXPECT_EQ(some.materials, g.batch(all, {}, {0.3, 5}).materials);  // deterministic
  EXPECT_NE(some.materials, g.batch(all, {}, {0.3, 6}).materials);  // and the seed's
  int dropped = 0;
  for (std::size_t i = 1; i < some.materials.size(); i += 2) dropped += some.materials[i] == 0.0f;
  EXPECT_GT(dropped, 30);  // of 160 values, p = 0.3: 48 expected
  EXPECT_LT(dropped, 70);
  EXPECT_EQ(some.nodes, told.nodes);  // nothing else changes
}
}  // namespace
}  // namespace pushgn::train
