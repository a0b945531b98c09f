// The MuJoCo side of pushgn evalplan: ground-truth outcomes, tasks, plan execution, the heuristic.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/eval_tasks.hpp"
#include "planner/mujoco_outcome.hpp"
#include "planner/planner_test_support.hpp"
#include "pushgn/io.hpp"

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

// Many pushes of one scene share one settled simulation, each started from its saved state: the
// same bytes as a fresh simulation per push, whatever ran before (a clutter task of 8 boxes; pushes
// that move several boxes, one that misses, and the sleep and fast-forward shortcuts on).
TEST(MujocoOutcome, OneSettledSceneForManyPushes) {
  const EvalTask task = cli::make_task(config(), cli::TaskFamily::clutter, 5, 3);
  ASSERT_GE(task.scene.objects.size(), 6u);
  std::vector<Push> pushes;
  for (std::size_t i = 0; i < task.scene.objects.size(); ++i) {
    const Vec3& c = task.scene.objects[i].position;
    const double yaw = 0.7 * static_cast<double>(i);
    pushes.push_back({{std::cos(yaw), std::sin(yaw), 0}, {c[0], c[1], 0.065}});
  }
  pushes.push_back({{1, 0, 0}, {5, 5, 0.065}});  // far from everything
  cli::MujocoOutcomeModel shared(task.physics, config().settle, config().shortcuts);
  cli::MujocoOutcomeModel fresh(task.physics, config().settle, config().shortcuts);
  std::vector<Scene> together;
  shared.predict(task.scene, pushes, together);
  std::vector<Scene> scenes(pushes.size(), task.scene), runs;
  scenes[3].objects[0].position[0] += 0.01;  // three runs of one scene in the multi-scene call
  shared.predict(scenes, pushes, runs);
  ASSERT_EQ(together.size(), pushes.size());
  double moved = 0;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const Scene alone = fresh.simulate(task.scene, pushes[i]);
    const Scene alone_run = fresh.simulate(scenes[i], pushes[i]);
    for (std::size_t k = 0; k < alone.objects.size(); ++k) {
      EXPECT_EQ(together[i].objects[k].position, alone.objects[k].position) << i << " " << k;
      EXPECT_EQ(together[i].objects[k].rotation, alone.objects[k].rotation) << i << " " << k;
      EXPECT_EQ(together[i].objects[k].name, alone.objects[k].name);
      EXPECT_EQ(runs[i].objects[k].position, alone_run.objects[k].position) << i << " " << k;
      const Vec3 &a = alone.objects[k].position, &b = task.scene.objects[k].position;
      moved = std::max(moved, std::hypot(a[0] - b[0], a[1] - b[1]));
    }
  }
  EXPECT_GT(moved, 0.02);  // the pushes did move boxes
  EXPECT_EQ(shared.simulated(), 2 * static_cast<long long>(pushes.size()));
}

TEST(MujocoOutcome, TheTargetIsTheBoxUnderTheEndpoint) {
  const Scene s = {{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.3, 0, 0.1, 0.1, 0.1)}};
  EXPECT_EQ(cli::push_target(s, {{1, 0, 0}, {0.31, 0.02, 0.065}}), 1);
  EXPECT_EQ(cli::push_target(s, {{1, 0, 0}, {0.1, 0.0, 0.065}}), 0);  // nearest
}

TEST(EvalTasks, DeterministicScenesAndGoalsThatDoNotHoldYet) {
  for (std::uint64_t i = 0; i < 4; ++i) {
    const EvalTask a = cli::make_task(config(), cli::TaskFamily::basic, 11, i),
                   b = cli::make_task(config(), cli::TaskFamily::basic, 11, i);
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

TEST(EvalTasks, FamiliesHaveTheirObjectCountsAndGoals) {
  EXPECT_EQ(cli::parse_task_family("clutter"), cli::TaskFamily::clutter);
  EXPECT_THROW(cli::parse_task_family("chaos"), Error);
  for (std::uint64_t i = 0; i < 3; ++i) {
    const EvalTask clutter = cli::make_task(config(), cli::TaskFamily::clutter, 7, i);
    EXPECT_GE(clutter.scene.objects.size(), 6u);
    EXPECT_LE(clutter.scene.objects.size(), 10u);
    ASSERT_EQ(clutter.goal.relations.size(), 1u);
    EXPECT_TRUE(clutter.goal.stay_put);
    EXPECT_FALSE(evaluate_goal(clutter.scene, clutter.scene, clutter.goal).satisfied);

    const EvalTask compound = cli::make_task(config(), cli::TaskFamily::compound, 7, i);
    EXPECT_GE(compound.scene.objects.size(), 3u);
    EXPECT_LE(compound.scene.objects.size(), 5u);
    ASSERT_EQ(compound.goal.relations.size(), 2u);
    const Relation &r1 = compound.goal.relations[0], &r2 = compound.goal.relations[1];
    EXPECT_EQ(r1.subject, r2.subject);  // sharing their subject, with two references
    EXPECT_NE(r1.reference, r2.reference);
    EXPECT_NE(r2.reference, r2.subject);
    EXPECT_FALSE(evaluate_goal(compound.scene, compound.scene, compound.goal).satisfied);
    EXPECT_NE(goal_to_string(compound.goal, compound.scene).find(" and "), std::string::npos);
  }
  // noisy: the basic task at even indices, the clutter task at odd ones.
  const EvalTask even = cli::make_task(config(), cli::TaskFamily::noisy, 7, 2);
  const EvalTask odd = cli::make_task(config(), cli::TaskFamily::noisy, 7, 3);
  EXPECT_EQ(even.scene.objects[0].position,
            cli::make_task(config(), cli::TaskFamily::basic, 7, 2).scene.objects[0].position);
  EXPECT_EQ(odd.scene.objects[0].position,
            cli::make_task(config(), cli::TaskFamily::clutter, 7, 3).scene.objects[0].position);
}

// crowded: 15-30 boxes that do not overlap, one relation that does not hold yet.
TEST(EvalTasks, CrowdedTasksHaveFifteenToThirtyBoxesApart) {
  EXPECT_EQ(cli::parse_task_family("crowded"), cli::TaskFamily::crowded);
  for (std::uint64_t i = 0; i < 2; ++i) {
    const EvalTask t = cli::make_task(config(), cli::TaskFamily::crowded, 3, i);
    const std::size_t n = t.scene.objects.size();
    EXPECT_GE(n, 15u);
    EXPECT_LE(n, 30u);
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = a + 1; b < n; ++b)
        EXPECT_GT(footprint_gap(footprint(t.scene.objects[a]), footprint(t.scene.objects[b])), -2e-3) << a << ", " << b;
    }
    ASSERT_EQ(t.goal.relations.size(), 1u);
    EXPECT_TRUE(t.goal.stay_put);
    EXPECT_FALSE(evaluate_goal(t.scene, t.scene, t.goal).satisfied);
  }
}

TEST(EvalTasks, ShapesTasksHaveACylinderAndNamesThatSayTheShape) {
  EXPECT_EQ(cli::parse_task_family("shapes"), cli::TaskFamily::shapes);
  int cylinders = 0, lying = 0, boxes = 0;
  for (std::uint64_t i = 0; i < 6; ++i) {
    const EvalTask a = cli::make_task(config(), cli::TaskFamily::shapes, 5, i),
                   b = cli::make_task(config(), cli::TaskFamily::shapes, 5, i);
    const std::size_t n = a.scene.objects.size();
    ASSERT_GE(n, 2u);
    ASSERT_LE(n, 6u);
    ASSERT_EQ(n, b.scene.objects.size());
    bool any = false;
    for (std::size_t k = 0; k < n; ++k) {
      const Object& o = a.scene.objects[k];
      EXPECT_EQ(o.position, b.scene.objects[k].position);  // deterministic in (seed, index)
      const bool cylinder = o.shape == ShapeKind::cylinder;
      any |= cylinder;
      cylinders += cylinder, boxes += !cylinder;
      // A lying cylinder's axis is horizontal; its centre rests at r, a standing one's at h / 2.
      if (cylinder && std::abs(o.rotation[8]) < 0.5) ++lying;
      EXPECT_EQ(o.name, (cylinder ? "can" : "box") + std::to_string(k));
      EXPECT_NEAR(o.position[2], resting_height(o), 3e-3) << o.name << " settled on the table";
    }
    EXPECT_TRUE(any) << "task " << i << " has a cylinder";
    ASSERT_EQ(a.goal.relations.size(), 1u);
    EXPECT_FALSE(evaluate_goal(a.scene, a.scene, a.goal).satisfied);
  }
  EXPECT_GT(boxes, 0);
  EXPECT_GT(lying, 0);
  EXPECT_GT(cylinders, lying);  // standing ones too
}

// Volume enclosed by a closed triangle mesh, positive when its triangles turn counter-clockwise
// seen from outside (divergence theorem).
double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

TEST(EvalTasks, ObstacleTasksHaveFixturesTheBoxesDoNotOverlap) {
  EXPECT_EQ(cli::parse_task_family("obstacles"), cli::TaskFamily::obstacles);
  for (std::uint64_t i = 0; i < 4; ++i) {
    const EvalTask a = cli::make_task(config(), cli::TaskFamily::obstacles, 9, i),
                   b = cli::make_task(config(), cli::TaskFamily::obstacles, 9, i);
    const std::size_t n = a.scene.objects.size();
    ASSERT_GE(n, 2u);
    ASSERT_LE(n, 5u);
    ASSERT_EQ(a.obstacles.meshes.size(), 1u);  // one L-shaped fixture, 0-2 plain boxes
    ASSERT_LE(a.obstacles.boxes.size(), 2u);
    ASSERT_EQ(a.fixtures.size(), 2 + a.obstacles.boxes.size());  // the L simulated as its two arms
    ASSERT_EQ(a.fixtures.size(), b.fixtures.size());
    for (std::size_t k = 0; k < a.fixtures.size(); ++k) EXPECT_EQ(a.fixtures[k].position, b.fixtures[k].position);
    ASSERT_EQ(a.goal.relations.size(), 1u);
    EXPECT_LT(a.goal.relations[0].subject, static_cast<int>(n));
    EXPECT_LT(a.goal.relations[0].reference, static_cast<int>(n));
    EXPECT_FALSE(evaluate_goal(a.scene, a.scene, a.goal).satisfied);
    // The L's mesh: closed, outward, and as large as the two boxes MuJoCo simulates.
    const TriangleMesh& l = a.obstacles.meshes[0];
    EXPECT_EQ(l.vertices.size(), 12u);
    EXPECT_EQ(l.triangles.size(), 20u);
    const double arms = a.fixtures[0].size[0] * a.fixtures[0].size[1] * a.fixtures[0].size[2] +
                        a.fixtures[1].size[0] * a.fixtures[1].size[1] * a.fixtures[1].size[2];
    EXPECT_NEAR(signed_volume(l), arms, 1e-9 * (1 + arms));
    EXPECT_GT(arms, 0);
    // Settled boxes and fixtures do not overlap (beyond contact softness).
    for (const Object& o : a.scene.objects) {
      for (const Object& f : a.fixtures) EXPECT_GT(footprint_gap(footprint(o), footprint(f)), -2e-3);
    }
  }
}

TEST(EvalTasks, PusherMeetsAFixtureOnlyWhereItSweeps) {
  const Pusher pusher;  // 3 cm along the travel, 8 cm across, 5 mm to 12.5 cm above the table
  const Vec3 start{0, 0, 0.065}, end{0.3, 0, 0.065};
  auto meets = [&](double x, double y, double size, double height) {
    Object post = box("post", x, y, size, size, height);
    return cli::pusher_meets_fixture(start, end, pusher, {post});
  };
  EXPECT_TRUE(meets(0.15, 0.035, 0.02, 0.1));   // inside the pusher's width along the way
  EXPECT_FALSE(meets(0.15, 0.055, 0.02, 0.1));  // beside it
  EXPECT_TRUE(meets(-0.02, 0.0, 0.02, 0.1));    // clipped by the start pose's rear
  EXPECT_FALSE(meets(-0.05, 0.0, 0.02, 0.1));   // behind the start
  EXPECT_FALSE(meets(0.34, 0.0, 0.02, 0.1));    // beyond the end (front face at 0.315)
  EXPECT_FALSE(meets(0.15, 0.0, 0.02, 0.004));  // lower than the pusher's clearance
  // A diagonal travel: the same post met on the diagonal, missed off it.
  EXPECT_TRUE(
      cli::pusher_meets_fixture({0, 0, 0.065}, {0.3, 0.3, 0.065}, pusher, {box("p", 0.15, 0.15, 0.02, 0.02, 0.1)}));
  EXPECT_FALSE(
      cli::pusher_meets_fixture({0, 0, 0.065}, {0.3, 0.3, 0.065}, pusher, {box("p", 0.15, 0.0, 0.02, 0.02, 0.1)}));
}

TEST(MujocoOutcome, AFixtureStopsTheBoxAndStaysWhereItIs) {
  const Scene scene = {{box("a", 0, 0, 0.1, 0.1, 0.1)}};
  const Push push{{1, 0, 0}, {0, 0, 0.065}};                 // free, the box's centre ends near x = 0.065
  const Object wall = box("wall", 0.09, 0, 0.02, 0.4, 0.1);  // near face at x = 0.08: room for 3 cm
  cli::MujocoOutcomeModel free(physics(), config().settle, config().shortcuts);
  cli::MujocoOutcomeModel walled(physics(), config().settle, config().shortcuts, {wall});
  const double x_free = free.simulate(scene, push).objects[0].position[0];
  const Scene blocked = walled.simulate(scene, push);
  EXPECT_GT(x_free, 0.05);
  EXPECT_LT(blocked.objects[0].position[0], 0.035);          // against the wall, not through it
  EXPECT_NEAR(blocked.objects[0].position[2], 0.05, 0.005);  // still on the table
  ASSERT_EQ(blocked.objects.size(), 1u);                     // fixtures are not objects of the scene
}

TEST(EvalTasks, PoseNoiseIsDeterministicKeepsBoxesUprightAndHasItsSize) {
  const EvalTask task = cli::make_task(config(), cli::TaskFamily::clutter, 3, 0);
  const cli::PoseNoise none, noise{0.005, 2.0};
  const Scene same = cli::observe(task.scene, none, 3, 0, 0);
  EXPECT_EQ(same.objects[0].position, task.scene.objects[0].position);
  double sum_sq = 0, yaw_sq = 0;
  int n = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const Scene seen = cli::observe(task.scene, noise, 3, 0, k);
    const Scene again = cli::observe(task.scene, noise, 3, 0, k);
    for (std::size_t i = 0; i < seen.objects.size(); ++i) {
      const Object &o = seen.objects[i], &t = task.scene.objects[i];
      EXPECT_EQ(o.position, again.objects[i].position);
      EXPECT_EQ(o.position[2], t.position[2]);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(o.rotation[6 + c], t.rotation[6 + c], 1e-12);  // the up row kept
      validate_object(o, "observed");                                                        // still a proper rotation
      sum_sq += std::pow(o.position[0] - t.position[0], 2) + std::pow(o.position[1] - t.position[1], 2);
      // yaw between the two: angle of the x column's horizontal part
      const double a = std::atan2(o.rotation[3], o.rotation[0]) - std::atan2(t.rotation[3], t.rotation[0]);
      yaw_sq += std::pow(std::remainder(a, 2 * M_PI) * 180 / M_PI, 2);
      n += 1;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / (2 * n)), 0.005, 0.0005);  // sigma per axis
  EXPECT_NEAR(std::sqrt(yaw_sq / n), 2.0, 0.2);
  EXPECT_NE(cli::observe(task.scene, noise, 3, 0, 1).objects[0].position,
            cli::observe(task.scene, noise, 3, 0, 2).objects[0].position);
}

TEST(EvalTasks, ExecutionMatchesTheOutcomeModel) {
  // The feasibility check (outcome model) and the execution of a plan run the same physics.
  const EvalTask task = cli::make_task(config(), cli::TaskFamily::basic, 5, 0);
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
