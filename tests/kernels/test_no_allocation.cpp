// Steady-state prediction allocates nothing: a counting global operator new (this test binary
// only) around repeated calls with the same shapes.
#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "kernels/kernel_test_support.hpp"

namespace pushgn {
namespace {

using test::count_allocations;

class NoAllocation : public ::testing::TestWithParam<Precision> {};

TEST_P(NoAllocation, PredictGraphsInSteadyState) {
  for (const Aggregation aggregation :
       {Aggregation::sum, Aggregation::mean, Aggregation::graph_mean}) {  // mean: its count buffers
    std::mt19937_64 rng(40);
    Architecture a = Architecture::paper();
    a.aggregation = aggregation;
    ModelParams params = ModelParams::random(a, 41);
    params.trained_objects = {1, 10};  // every graph's count is checked against it
    Predictor pred(Model(std::move(params)), PredictorOptions{2, Isa::automatic, GetParam()});
    const GraphBatch b = test::random_batch(test::random_counts(60, 1, 10, rng), rng);
    GraphPrediction out;
    pred.predict_graphs(b, out);  // sizes the workspace and the outputs
    EXPECT_EQ(count_allocations([&] {
                for (int i = 0; i < 3; ++i) pred.predict_graphs(b, out);
              }),
              0);
    // A smaller batch fits the same workspace.
    const GraphBatch small = test::random_batch({2, 7, 1}, rng);
    pred.predict_graphs(small, out);
    EXPECT_EQ(count_allocations([&] { pred.predict_graphs(small, out); }), 0);
  }
}

// Scene prediction in steady state allocates nothing either: not per push (5 or 400 pushes), and
// not per object (the input checks build their message strings only for a bad object), with or
// without trained object counts to check.
TEST_P(NoAllocation, ScenePredictionInSteadyState) {
  std::mt19937_64 rng(42);
  ModelParams params = ModelParams::random(Architecture::paper(), 43);
  const Model unrecorded(params);
  params.trained_objects = {1, 10};
  const Model recorded(params);
  const Scene s = test::random_scene(5, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 400; ++i) pushes.push_back(test::random_push(s, rng));
  for (const auto& [mirror, model] : {std::pair{false, unrecorded}, std::pair{true, unrecorded},
                                      std::pair{false, recorded}}) {  // mirror averaging reuses its scenes too
    for (std::size_t n : {std::size_t{5}, std::size_t{400}}) {
      PredictorOptions options{2, Isa::automatic, GetParam()};
      options.mirror_average = mirror;
      Predictor pred(model, options);
      std::vector<Scene> out;
      const std::span<const Push> some(pushes.data(), n);
      pred.predict(s, some, out);
      EXPECT_EQ(count_allocations([&] { pred.predict(s, some, out); }), 0) << n << " pushes, mirror " << mirror;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Precision, NoAllocation, ::testing::Values(Precision::fp32, Precision::bf16, Precision::int8),
                         [](const ::testing::TestParamInfo<Precision>& i) {
                           return std::string(i.param == Precision::fp32   ? "fp32"
                                              : i.param == Precision::bf16 ? "bf16"
                                                                           : "int8");
                         });

}  // namespace
}  // namespace pushgn
