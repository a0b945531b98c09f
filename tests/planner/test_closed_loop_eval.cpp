// The closed-loop evaluation library (tools/planner/closed_loop_eval.hpp) that `pushgn evalplan`
// prints: determinism, totals that add up from the per-task reports, settings checks.
#include <gtest/gtest.h>

#include "planner/closed_loop_eval.hpp"

namespace pushgn::cli {
namespace {

constexpr const char* kWeights = "weights/pushgn-general-v3.pgnw";
// A random model with pusher, shape and material inputs (pushgn random-weights).
constexpr const char* kShapeWeights = "tests/fuzz/corpus/weights/tiny-shape-material.pgnw";

EvalPlanSettings basic(bool baselines) {
  EvalPlanSettings s;
  s.seed = 4;
  s.candidates = 40;
  s.physics = baselines;
  s.heuristic = baselines;
  return s;
}

TEST(ClosedLoopEvaluation, ATaskIsAFunctionOfSeedAndIndex) {
  ClosedLoopEvaluation a(Model::load(kWeights), basic(false)), b(Model::load(kWeights), basic(false));
  const TaskReport second = a.run(1);
  b.run(0);  // other tasks first change nothing
  const TaskReport again = b.run(1);
  EXPECT_EQ(second.goal, again.goal);
  EXPECT_EQ(second.objects, again.objects);
  EXPECT_EQ(second.feasible, again.feasible);
  EXPECT_EQ(second.model.predicted, again.model.predicted);
  EXPECT_EQ(second.model.success, again.model.success);
  EXPECT_EQ(second.model.pushes, again.model.pushes);
  EXPECT_EQ(second.model.predicted_margin, again.model.predicted_margin);
}

TEST(ClosedLoopEvaluation, TotalsAddUpFromTheTaskReports) {
  ClosedLoopEvaluation eval(Model::load(kWeights), basic(true));
  int feasible = 0, success = 0, floor_success = 0, physics_success = 0;
  long long pushes = 0;
  for (long long t = 0; t < 3; ++t) {
    const TaskReport r = eval.run(t);
    ASSERT_TRUE(r.physics && r.heuristic) << "both baselines were asked for";
    EXPECT_GE(r.objects, 2u);
    EXPECT_LE(r.objects, 5u) << "the basic family";
    EXPECT_FALSE(r.goal.empty());
    feasible += r.feasible;
    success += r.model.success;
    physics_success += r.physics->success;
    floor_success += r.heuristic->success;
    pushes += r.model.pushes;
    EXPECT_TRUE(!r.model.success || r.model.predicted) << "a plan that did not predict success is not executed";
    EXPECT_EQ(r.json()["model"]["success"], r.model.success);
  }
  EXPECT_EQ(eval.model_stats().tasks, 3);
  EXPECT_EQ(eval.feasible(), feasible);
  EXPECT_EQ(eval.model_stats().feasible, feasible);
  EXPECT_EQ(eval.model_stats().success, success);
  EXPECT_EQ(eval.model_stats().pushes, pushes);
  EXPECT_EQ(eval.physics_stats().success, physics_success);
  EXPECT_EQ(eval.heuristic_stats().success, floor_success);
  EXPECT_GT(eval.simulated(), 0) << "MuJoCo decided feasibility";
  EXPECT_EQ(eval.model_stats().json()["tasks"], 3);
}

TEST(ClosedLoopEvaluation, RefusesSettingsOutOfRange) {
  EvalPlanSettings s = basic(false);
  s.max_pushes = 6;
  EXPECT_THROW(ClosedLoopEvaluation(Model::load(kWeights), s), Error);
  s = basic(false);
  s.noise_samples = 2;  // without pose noise
  EXPECT_THROW(ClosedLoopEvaluation(Model::load(kWeights), s), Error);
}

TEST(ClosedLoopEvaluation, TheShapesFamilyNeedsAModelWithShapeInputs) {
  EvalPlanSettings s = basic(false);
  s.family = TaskFamily::shapes;
  try {
    ClosedLoopEvaluation eval(Model::load(kWeights), s);  // general-v3 reads boxes only
    ADD_FAILURE() << "a box-only model was given cylinders";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("boxes only"), std::string::npos) << e.what();
  }
  // A (random) model with shape inputs plans and executes a mixed task, deterministically.
  ClosedLoopEvaluation a(Model::load(kShapeWeights), s), b(Model::load(kShapeWeights), s);
  const TaskReport first = a.run(0), again = b.run(0);
  EXPECT_GE(first.objects, 2u);
  EXPECT_EQ(first.goal, again.goal);
  EXPECT_EQ(first.model.pushes, again.model.pushes);
  EXPECT_EQ(first.model.predicted_margin, again.model.predicted_margin);
  EXPECT_EQ(first.model.success, again.model.success);
}

TEST(WilsonInterval, MatchesHandComputedValues) {
  // 8 of 10: centre (0.8 + 0.19208) / 1.38415, half 1.95996 sqrt(0.016 + 0.0096) / 1.38415.
  const auto [lo, hi] = wilson95(8, 10);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
  EXPECT_EQ(wilson95(0, 0).second, 1.0);
}

}  // namespace
}  // namespace pushgn::cli
