// The MuJoCo side of pushgn evalplan: ground-truth outcomes, tasks, plan execution, the heuristic.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/eval_tasks.hpp"
#include "planner/mujoco_outcome.hpp"
#include "planner/planner_test_support.hpp"

namespace pushgn {
namespace {

using cli::EvalTask;
using test::box;

datagen::GeneratorConfig config() { return {}; }

datagen::ScenePhysics physics() { return cli::fixed_physics(config()); }

TEST(MujocoOutcome, ACentredPushSlidesTheBoxAlongD) {
  cli::MujocoOutcomeModel model(physics(), config().settle, config().shortcuts);
  const Scene scene = {{box("a", 0, 0, 0.1, 0.1, 0.1)}};
  // The pusher's front face stops 1.5 cm past the centre: the box's rear moves from -5 to +1.5 cm.
  const Scene after = model.simulate(scene, {{1, 0, 0}, {0, 0, 0.065}});
  EXPECT_NEAR(after.objects[0].position[0], 0.065, 0.02);
  EXPECT_NEAR(after.objects[0].position[1], 0.0, 0.015);
  EXPECT_EQ(after.objects[0].name, "a");
  // A push beside the box touches nothing.
  const Scene missed = model.simulate({{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.5, 0.5, 0.1, 0.1, 0.1)}},
                                      {{0, 1, 0}, {0.5, 0.5, 0.065}});
  EXPECT_LT(std::hypot(missed.objects[0].position[0], missed.objects[0].position[1]), 1e-3);
  EXPECT_EQ(model.simulated(), 2);
}

TEST(MujocoOutcome, TheTargetIsTheBoxUnderTheEndpoint) {
  const Scene s = {{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.3, 0, 0.1, 0.1, 0.1)}};
  EXPECT_EQ(cli::push_target(s, {{1, 0, 0}, {0.31, 0.02, 0.065}}), 1);
  EXPECT_EQ(cli::push_target(s, {{1, 0, 0}, {0.1, 0.0, 0.065}}), 0);  // nearest
}

TEST(EvalTasks, DeterministicScenesAndGoalsThatDoNotHoldYet) {
  for (std::uint64_t i = 0; i < 4; ++i) {
    const EvalTask a = cli::make_task(config(), 11, i), b = cli::make_task(config(), 11, i);
    ASSERT_GE(a.scene.objects.size(), 2u);
    ASSERT_LE(a.scene.objects.size(), 5u);
    ASSERT_EQ(a.scene.objects.size(), b.scene.objects.size());
    for (std::size_t k = 0; k < a.scene.objects.size(); ++k) {
      EXPECT_EQ(a.scene.objects[k].position, b.scene.objects[k].position);
      EXPECT_EQ(a.scene.objects[k].name, "box" + std::to_string(k));
    }
    ASSERT_EQ(a.goal.relations.size(), 1u);
    EXPECT_EQ(a.goal.relations[0].kind, b.goal.relations[0].kind);
    EXPECT_FALSE(evaluate_goal(a.scene, a.scene, a.goal).satisfied);
  }
}

TEST(EvalTasks, ExecutionMatchesTheOutcomeModel) {
  // The feasibility check (outcome model) and the execution of a plan run the same physics.
  const EvalTask task = cli::make_task(config(), 5, 0);
  cli::MujocoOutcomeModel model(task.physics, config().settle, config().shortcuts);
  const Object& t = task.scene.objects[0];
  const Push push{{0, 1, 0}, {t.position[0], t.position[1], 0.065}};
  const Scene a = model.simulate(task.scene, push);
  const Scene b = cli::execute_pushes(task, config(), {push}, {0});
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.objects[k].position[j], b.objects[k].position[j], 1e-9);
  }
}

TEST(Heuristic, PushesStraightTowardsTheGoal) {
  const Pusher pusher;
  int target = -1;
  // a left of b, goal right_of(a, b): push a to the right, from as far back in a as needed.
  Scene s = {{box("a", -0.3, 0, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}};
  Push p = cli::heuristic_push(s, parse_goal("right_of(a, b)", s), pusher, target);
  EXPECT_EQ(target, 0);
  EXPECT_NEAR(p.direction[0], 1.0, 1e-12);
  EXPECT_NEAR(p.endpoint[0], -0.25, 1e-12);  // the far side: the longest push
  EXPECT_NEAR(p.endpoint[2], 0.065, 1e-12);
  // near(a, b) with a 0.4 m gap: towards b.
  s = {{box("a", 0.5, 0, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}};
  p = cli::heuristic_push(s, parse_goal("near(a, b)", s), pusher, target);
  EXPECT_NEAR(p.direction[0], -1.0, 1e-12);
  // apart(a, b) with a 2 cm gap: away from b by 13 cm; a push moves a box at most its depth + 1.5 cm.
  s = {{box("a", 0.12, 0, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}};
  p = cli::heuristic_push(s, parse_goal("apart(a, b)", s), pusher, target);
  EXPECT_NEAR(p.direction[0], 1.0, 1e-12);
  EXPECT_TRUE(footprint_contains(footprint(s.objects[0]), {p.endpoint[0], p.endpoint[1]}));
}

}  // namespace
}  // namespace pushgn
