// The batched executor (Predictor's fast path) against the reference forward pass: every ISA
// level on this machine, fp32, bf16 and int8, random models and batches of mixed object counts, other
// architectures, arbitrary edge lists, and the determinism the executor promises.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "kernels/kernel_test_support.hpp"
#include "model/reference_forward.hpp"

namespace pushgn {
namespace {

// Errors are relative to max(|reference value|, RMS of the reference tensor)
// (test::relative_error). fp32 paths differ from the reference only in summation order.
constexpr double kFp32Tolerance = 1e-4;
// bf16 paths round weights and process-block activations to 8 significant bits
// (docs/performance.md): the documented bound is 0.1 for the worst element and 0.02 for the RMS
// error (measured on these models, every ISA: at most 0.079 and 0.015; on the trained paper
// model the mean position error does not change measurably).
constexpr double kBf16Worst = 0.1;
constexpr double kBf16Rms = 0.02;
// int8 paths quantise the input of every process-block layer and of the encoders' and decoders'
// inner layers per row to 8 bits, and the weights per output channel (docs/performance.md): on
// these random models, every ISA, at most 0.244 (worst element) and 0.047 (RMS), about three
// times bf16's (0.180 and 0.030 with the encoders and decoders in fp32). Random weights amplify
// the quantisation error over the 10 steps; on the trained models int8 costs at most +0.0033 cm
// (docs/performance.md, "int8 accuracy").
constexpr double kInt8Worst = 0.25;
constexpr double kInt8Rms = 0.05;

GraphPrediction reference(const ModelParams& p, const GraphBatch& b) {
  GraphPrediction out;
  detail::reference_forward(p, b, out);
  return out;
}

GraphPrediction fast(const ModelParams& p, const GraphBatch& b, PredictorOptions o) {
  Predictor pred(Model(p), o);
  GraphPrediction out;
  pred.predict_graphs(b, out);
  return out;
}

// fp32: worst element within kFp32Tolerance. bf16 / int8: worst element within kBf16Worst /
// kInt8Worst and RMS error within kBf16Rms / kInt8Rms of the output's RMS.
void expect_close(const GraphPrediction& got, const GraphPrediction& want, Precision precision) {
  const double worst = precision == Precision::bf16   ? kBf16Worst
                       : precision == Precision::int8 ? kInt8Worst
                                                      : kFp32Tolerance;
  EXPECT_LE(test::relative_error(got.nodes, want.nodes), worst);
  EXPECT_LE(test::relative_error(got.edges, want.edges), worst);
  if (precision != Precision::fp32) {
    const double rms = precision == Precision::bf16 ? kBf16Rms : kInt8Rms;
    EXPECT_LE(test::rms_relative_error(got.nodes, want.nodes), rms);
    EXPECT_LE(test::rms_relative_error(got.edges, want.edges), rms);
  }
}

bool same_bytes(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

struct Path {
  Isa isa;
  Precision precision;
};

std::vector<Path> all_paths() {
  std::vector<Path> out;
  for (Isa isa : test::supported_isas()) {
    out.push_back({isa, Precision::fp32});
    out.push_back({isa, Precision::bf16});
    out.push_back({isa, Precision::int8});
  }
  return out;
}

class FastForward : public ::testing::TestWithParam<Path> {
 protected:
  PredictorOptions options(int threads = 2) const { return {threads, GetParam().isa, GetParam().precision, false}; }
  Precision precision() const { return GetParam().precision; }
};

TEST_P(FastForward, PaperModelMixedObjectCounts) {
  std::mt19937_64 rng(20);
  const ModelParams p = ModelParams::random(Architecture::paper(), 31);
  const GraphBatch b = test::random_batch(test::random_counts(24, 1, 10, rng), rng);
  expect_close(fast(p, b, options()), reference(p, b), precision());
}

TEST_P(FastForward, OtherArchitectures) {
  std::mt19937_64 rng(21);
  // Odd widths (partial tiles, odd bf16 K), one- and three-layer core MLPs, no residual,
  // absolute output, ReLU on MLP outputs.
  Architecture odd = test::small_architecture(13, 3);
  odd.mlps[kCoreEdge].layers = {13};
  odd.mlps[kCoreNode].layers = {21, 17, 13};
  odd.mlps[kCoreGlobal].activate_final = true;
  Architecture flat = test::small_architecture(40, 4);
  flat.residual = false;
  flat.output = OutputMode::absolute;
  flat.mlps[kDecoderNode].activate_final = true;
  for (const Architecture& a : {odd, flat, test::small_architecture(32, 2)}) {
    const ModelParams p = ModelParams::random(a, 32);
    const GraphBatch b = test::random_batch(test::random_counts(17, 1, 10, rng), rng);
    expect_close(fast(p, b, options()), reference(p, b), precision());
  }
}

// A model with pusher inputs (docs/model.md): each graph's own pusher, against the reference; the
// pusher changes the prediction, and only of its own graph.
TEST_P(FastForward, PusherInputs) {
  std::mt19937_64 rng(27);
  Architecture a = test::small_architecture(24, 3);
  a.set_pusher_inputs(true);
  ModelParams p = ModelParams::random(a, 38);
  p.node_in.mean[15] = 0.08f;  // the pusher columns normalised as a trainer would
  p.node_in.std[15] = 0.012f;
  p.node_in.mean[16] = 0.035f;
  p.node_in.std[16] = 0.009f;
  GraphBatch b = test::random_batch(test::random_counts(15, 1, 10, rng), rng);
  std::uniform_real_distribution<float> width(0.06f, 0.10f), depth(0.02f, 0.05f);
  for (std::size_t g = 0; g < b.pushers.size() / 2; ++g) {
    b.pushers[2 * g] = width(rng);
    b.pushers[2 * g + 1] = depth(rng);
  }
  const GraphPrediction base = fast(p, b, options());
  expect_close(base, reference(p, b), precision());

  GraphBatch wider = b;
  wider.pushers[2 * 4] += 0.02f;  // graph 4 only
  const GraphPrediction moved = fast(p, wider, options());
  expect_close(moved, reference(p, wider), precision());
  for (int g = 0; g < b.graphs(); ++g) {
    const auto first = base.nodes.begin() + b.node_offset[g] * kNodeFeatures;
    const auto last = base.nodes.begin() + b.node_offset[g + 1] * kNodeFeatures;
    const bool same = std::equal(first, last, moved.nodes.begin() + b.node_offset[g] * kNodeFeatures);
    EXPECT_EQ(same, g != 4) << "graph " << g;
  }
}

TEST_P(FastForward, SingleObjectGraphsAndEmptyBatch) {
  std::mt19937_64 rng(22);
  const ModelParams p = ModelParams::random(Architecture::paper(), 33);
  const GraphBatch ones = test::random_batch(std::vector<int>(9, 1), rng);
  expect_close(fast(p, ones, options()), reference(p, ones), precision());
  const GraphPrediction none = fast(p, GraphBatch{}, options());
  EXPECT_TRUE(none.nodes.empty());
  EXPECT_TRUE(none.edges.empty());
}

// `full` with only the edges k that keep(k) accepts, shuffled within each graph.
template <class Keep>
GraphBatch some_edges(const GraphBatch& full, Keep keep, std::mt19937_64& rng) {
  GraphBatch b;
  b.nodes = full.nodes;
  b.node_offset = full.node_offset;
  b.pushers = full.pushers;
  for (int g = 0; g < full.graphs(); ++g) {
    std::vector<int> kept;
    for (int k = full.edge_offset[g]; k < full.edge_offset[g + 1]; ++k) {
      if (keep(k)) kept.push_back(k);
    }
    std::shuffle(kept.begin(), kept.end(), rng);
    for (int k : kept) {
      b.edges.insert(b.edges.end(), &full.edges[k * kEdgeFeatures], &full.edges[(k + 1) * kEdgeFeatures]);
      b.senders.push_back(full.senders[k]);
      b.receivers.push_back(full.receivers[k]);
    }
    b.edge_offset.push_back(static_cast<std::int32_t>(b.senders.size()));
  }
  return b;
}

// Radius-limited (incomplete) graphs with edges in random order: the receiver-index path.
TEST_P(FastForward, ArbitraryEdgeLists) {
  std::mt19937_64 rng(23);
  const ModelParams p = ModelParams::random(test::small_architecture(24, 3), 34);
  const GraphBatch full = test::random_batch(test::random_counts(12, 1, 10, rng), rng);
  const GraphBatch b = some_edges(
      full, [&](int k) { return std::hypot(full.edges[k * kEdgeFeatures], full.edges[k * kEdgeFeatures + 1]) < 0.6f; },
      rng);
  ASSERT_LT(b.total_edges(), full.total_edges());
  expect_close(fast(p, b, options()), reference(p, b), precision());
}

// Mean aggregation (docs/model.md) against the reference, on complete graphs of mixed counts and
// on incomplete, shuffled edge lists (nodes without incoming edges, receivers out of order). It
// changes every graph with edges and none without (a one-node graph pools its node alone).
TEST_P(FastForward, MeanAggregation) {
  std::mt19937_64 rng(28);
  Architecture a = Architecture::paper();
  a.aggregation = Aggregation::mean;
  ModelParams mean = ModelParams::random(a, 39);
  std::vector<int> counts = test::random_counts(20, 1, 10, rng);
  counts[0] = counts[7] = 1;
  const GraphBatch full = test::random_batch(counts, rng);
  const GraphPrediction got = fast(mean, full, options());
  expect_close(got, reference(mean, full), precision());

  ModelParams sum = mean;
  sum.arch.aggregation = Aggregation::sum;
  const GraphPrediction summed = fast(sum, full, options());
  int with_edges = 0;
  for (int g = 0; g < full.graphs(); ++g) {
    const auto first = got.nodes.begin() + full.node_offset[g] * kNodeFeatures;
    const auto last = got.nodes.begin() + full.node_offset[g + 1] * kNodeFeatures;
    const bool same = std::equal(first, last, summed.nodes.begin() + full.node_offset[g] * kNodeFeatures);
    const bool edges = full.edge_offset[g + 1] > full.edge_offset[g];
    EXPECT_EQ(same, !edges) << "graph " << g;
    with_edges += edges;
  }
  EXPECT_GT(with_edges, 10);

  const GraphBatch sparse = some_edges(
      full, [&](int k) { return full.receivers[k] % 3 != 0 && rng() % 2 == 0; }, rng);
  expect_close(fast(mean, sparse, options()), reference(mean, sparse), precision());
}

// graph_mean aggregation (sums to receivers, means to the graph) against the reference, complete
// and sparse; it differs from both sum and mean wherever a graph has more than one node.
TEST_P(FastForward, GraphMeanAggregation) {
  std::mt19937_64 rng(29);
  Architecture a = Architecture::paper();
  a.aggregation = Aggregation::graph_mean;
  ModelParams p = ModelParams::random(a, 41);
  const GraphBatch full = test::random_batch(test::random_counts(16, 2, 10, rng), rng);
  const GraphPrediction got = fast(p, full, options());
  expect_close(got, reference(p, full), precision());
  for (Aggregation other : {Aggregation::sum, Aggregation::mean}) {
    ModelParams q = p;
    q.arch.aggregation = other;
    EXPECT_GT(test::max_abs_diff(fast(q, full, options()).nodes, got.nodes), 1e-4) << aggregation_name(other);
  }
  const GraphBatch sparse = some_edges(
      full, [&](int k) { return full.receivers[k] % 3 != 0 && rng() % 2 == 0; }, rng);
  expect_close(fast(p, sparse, options()), reference(p, sparse), precision());
}

// Same bytes for any thread count, and a graph's result does not depend on its batch.
TEST_P(FastForward, DeterministicAcrossThreadsAndBatches) {
  std::mt19937_64 rng(24);
  const ModelParams p = ModelParams::random(Architecture::paper(), 35);
  const GraphBatch b = test::random_batch(test::random_counts(40, 1, 10, rng), rng);
  const GraphPrediction one = fast(p, b, options(1));
  for (int threads : {2, 3, 5}) {
    const GraphPrediction many = fast(p, b, options(threads));
    EXPECT_TRUE(same_bytes(one.nodes, many.nodes)) << threads << " threads";
    EXPECT_TRUE(same_bytes(one.edges, many.edges)) << threads << " threads";
  }
  for (int g : {0, 17, 39}) {
    GraphBatch alone;
    alone.nodes.assign(b.nodes.begin() + b.node_offset[g] * kNodeFeatures,
                       b.nodes.begin() + b.node_offset[g + 1] * kNodeFeatures);
    alone.edges.assign(b.edges.begin() + b.edge_offset[g] * kEdgeFeatures,
                       b.edges.begin() + b.edge_offset[g + 1] * kEdgeFeatures);
    for (int k = b.edge_offset[g]; k < b.edge_offset[g + 1]; ++k) {
      alone.senders.push_back(b.senders[k] - b.node_offset[g]);
      alone.receivers.push_back(b.receivers[k] - b.node_offset[g]);
    }
    alone.pushers.assign(b.pushers.begin() + g * kPusherFeatures, b.pushers.begin() + (g + 1) * kPusherFeatures);
    alone.node_offset = {0, b.node_offset[g + 1] - b.node_offset[g]};
    alone.edge_offset = {0, b.edge_offset[g + 1] - b.edge_offset[g]};
    const GraphPrediction solo = fast(p, alone, options(1));
    EXPECT_EQ(
        std::memcmp(solo.nodes.data(), &one.nodes[b.node_offset[g] * kNodeFeatures], solo.nodes.size() * sizeof(float)),
        0)
        << "graph " << g;
  }
}

// Scene prediction on the fast path agrees with the reference path.
TEST_P(FastForward, ScenePredictionMatchesReferencePredictor) {
  std::mt19937_64 rng(25);
  const Model model(ModelParams::random(Architecture::paper(), 36));
  const Scene s = test::random_scene(4, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 30; ++i) pushes.push_back(test::random_push(s, rng));
  Predictor quick(model, options()), oracle(model, PredictorOptions{1, Isa::automatic, Precision::fp32, true});
  std::vector<Scene> a, b;
  quick.predict(s, pushes, a);
  oracle.predict(s, pushes, b);
  ASSERT_EQ(a.size(), b.size());
  const double tol = GetParam().precision == Precision::fp32 ? 1e-4 : 3e-2;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      EXPECT_EQ(a[i].objects[k].name, b[i].objects[k].name);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[i].objects[k].position[c], b[i].objects[k].position[c], tol * 10);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Path, FastForward, ::testing::ValuesIn(all_paths()),
                         [](const ::testing::TestParamInfo<Path>& i) {
                           return std::string(isa_name(i.param.isa)) + (i.param.precision == Precision::bf16 ? "_bf16"
                                                                        : i.param.precision == Precision::int8
                                                                            ? "_int8"
                                                                            : "_fp32");
                         });

TEST(FastForwardInput, InconsistentBatchesAreRejected) {
  std::mt19937_64 rng(26);
  Predictor pred(Model(ModelParams::random(test::small_architecture(8, 1), 37)));
  const GraphBatch good = test::random_batch({3, 2}, rng);
  GraphPrediction out;
  pred.predict_graphs(good, out);
  auto expect_rejected = [&](GraphBatch b, const char* what) {
    EXPECT_THROW(pred.predict_graphs(b, out), Error) << what;
  };
  GraphBatch b = good;
  b.receivers[0] = 4;  // node of the other graph
  expect_rejected(b, "edge leaving its graph");
  b = good;
  b.senders[7] = -1;
  expect_rejected(b, "negative sender");
  b = good;
  b.node_offset[1] = 6;
  expect_rejected(b, "decreasing node offsets");
  b = good;
  b.edges.pop_back();
  expect_rejected(b, "truncated edge features");
  b = good;
  b.receivers.pop_back();
  expect_rejected(b, "receiver list too short");
  b = good;
  b.edge_offset.pop_back();
  expect_rejected(b, "edge offsets too short");
  b = good;
  b.node_offset.clear();
  expect_rejected(b, "no node offsets");
  // A model without pusher inputs never reads them: a hand-built batch may leave them out.
  b = good;
  b.pushers.clear();
  EXPECT_NO_THROW(pred.predict_graphs(b, out));
  // One with pusher inputs needs every graph's, in range, on either path.
  Architecture a = test::small_architecture(8, 1);
  a.set_pusher_inputs(true);
  for (bool reference : {false, true}) {
    PredictorOptions o;
    o.reference = reference;
    Predictor pusher_pred(Model(ModelParams::random(a, 37)), o);
    pusher_pred.predict_graphs(good, out);
    auto expect_refused = [&](GraphBatch bad, const char* what) {
      EXPECT_THROW(pusher_pred.predict_graphs(bad, out), Error) << what << (reference ? " (reference)" : "");
    };
    b = good;
    b.pushers.pop_back();
    expect_refused(b, "a graph without its pusher");
    b = good;
    b.pushers.clear();
    expect_refused(b, "no pushers");
    b = good;
    b.pushers[1] = NAN;
    expect_refused(b, "NaN pusher depth");
    b = good;
    b.pushers[0] = 0;
    expect_refused(b, "zero pusher width");
  }
}

TEST(FastForwardOptions, ResolutionAndEnvironment) {
  const Model model(ModelParams::random(test::small_architecture(8, 1), 38));
  const Predictor plain(model);
  EXPECT_GE(plain.options().threads, 1);
  EXPECT_EQ(plain.options().isa, best_isa());
  EXPECT_THROW(Predictor(model, PredictorOptions{-1}), Error);
  EXPECT_THROW(Predictor(model, PredictorOptions{100000}), Error);

  ASSERT_EQ(setenv("PUSHGN_ISA", "scalar", 1), 0);
  EXPECT_EQ(Predictor(model).options().isa, Isa::scalar);
  EXPECT_EQ(Predictor(model, PredictorOptions{1, best_isa()}).options().isa, best_isa());  // the API call wins
  ASSERT_EQ(setenv("PUSHGN_ISA", "sse9", 1), 0);
  EXPECT_THROW(Predictor{model}, Error);
  ASSERT_EQ(unsetenv("PUSHGN_ISA"), 0);
  for (Isa isa : {Isa::avx2, Isa::avx512, Isa::avx512bf16}) {
    if (static_cast<int>(isa) > static_cast<int>(best_isa())) {
      EXPECT_THROW(Predictor(model, PredictorOptions{1, isa}), Error);
    }
  }
  EXPECT_STREQ(isa_name(Isa::avx512bf16), "avx512bf16");
}

}  // namespace
}  // namespace pushgn
