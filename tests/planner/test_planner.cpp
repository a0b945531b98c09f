// The planner with an analytic outcome model (SlideModel): it finds single pushes, respects the
// stay-put constraint, chains pushes, clears a blocking object, honours obstacles, and is
// deterministic. Every plan is re-checked by replaying its pushes through the model.
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "planner/planner_test_support.hpp"
#include "planner/scoring.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

using test::box;
using test::SlideModel;

// Replays the plan's pushes through the model and checks the predicted scenes and the goal.
void expect_replay_satisfies(const Plan& plan, const Scene& scene, const Goal& goal) {
  SlideModel model;
  Scene now = scene;
  std::vector<char> movable(scene.objects.size(), 0);
  for (const PlannedPush& p : plan.pushes) {
    now = model.apply(now, p.push);
    movable[p.target] = 1;
    ASSERT_EQ(now.objects.size(), p.predicted.objects.size());
    for (std::size_t i = 0; i < now.objects.size(); ++i) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(now.objects[i].position[k], p.predicted.objects[i].position[k], 1e-12);
    }
  }
  const GoalResult r = evaluate_goal(scene, now, goal, movable);
  EXPECT_TRUE(r.satisfied);
  EXPECT_EQ(r.satisfied, plan.result.satisfied);
}

void expect_counts_add_up(const FilterCounts& f) {
  EXPECT_EQ(f.sampled, f.outside_reach + f.start_collision + f.no_contact + f.other_object_first + f.obstacle_in_path +
                           f.predicted);
}

// b at the origin, a above-right of it at 53 deg: not yet right of b.
Scene corner_scene() { return {{box("a", 0.12, 0.16, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}}; }

TEST(Planner, FindsASinglePushInOneBatchPlusRefinement) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = corner_scene();
  const Goal goal = parse_goal("right_of(a, b)", scene);
  ASSERT_FALSE(evaluate_goal(scene, scene, goal).satisfied);
  PlanOptions opt;
  opt.max_pushes = 1;
  const Plan plan = planner.plan(scene, goal, opt);
  ASSERT_TRUE(plan.satisfied);
  ASSERT_EQ(plan.pushes.size(), 1u);
  EXPECT_EQ(plan.pushes[0].target, 0);
  expect_replay_satisfies(plan, scene, goal);
  // 200 candidates in one batch, then two refinement rounds of 100.
  EXPECT_EQ(model.batches, 3);
  EXPECT_EQ(plan.expansions, 3);
  EXPECT_EQ(plan.filtered.sampled, 400);
  expect_counts_add_up(plan.filtered);
  EXPECT_GT(plan.result.relations[0].margin, 0);
  // The endpoint lies in a's footprint, at the pusher's height.
  const PlannedPush& p = plan.pushes[0];
  EXPECT_TRUE(footprint_contains(footprint(scene.objects[0]), {p.push.endpoint[0], p.push.endpoint[1]}));
  EXPECT_NEAR(p.push.endpoint[2], 0.065, 1e-12);
  EXPECT_NEAR(std::hypot(p.push.direction[0], p.push.direction[1]), 1.0, 1e-12);
}

TEST(Planner, PrefersRobustSuccesses) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = corner_scene();
  const Goal goal = parse_goal("right_of(a, b)", scene);
  PlanOptions opt;
  opt.max_pushes = 1;
  const Plan plan = planner.plan(scene, goal, opt);
  ASSERT_TRUE(plan.satisfied);
  EXPECT_TRUE(plan.robust);
  EXPECT_GE(plan.result.relations[0].margin, opt.robust_margin_deg);
  // Margins no push can give: still a success, not a robust one.
  opt.robust_margin_deg = 45;
  const Plan strict = planner.plan(scene, goal, opt);
  EXPECT_TRUE(strict.satisfied);
  EXPECT_FALSE(strict.robust);
  // Without a robust success the expansion refines extra_rounds (4) more rounds of 100.
  EXPECT_EQ(strict.filtered.sampled, 200 + (2 + 4) * 100);
  opt.extra_rounds = 0;
  EXPECT_EQ(planner.plan(scene, goal, opt).filtered.sampled, 400);
  opt.robust_margin_m = -1;
  EXPECT_THROW(planner.plan(scene, goal, opt), Error);
}

TEST(Planner, RefinementDoesNotLowerTheChosenUtility) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = corner_scene();
  const Goal goal = parse_goal("right_of(a, b)", scene);
  PlanOptions none;
  none.max_pushes = 1;
  none.refine_rounds = 0;
  PlanOptions refined = none;
  refined.refine_rounds = 3;
  const Plan a = planner.plan(scene, goal, none);
  const Plan b = planner.plan(scene, goal, refined);
  ASSERT_TRUE(a.satisfied && b.satisfied);
  // Same seed: the first 200 candidates are the same, refinement only adds.
  EXPECT_GE(b.robust, a.robust);
  if (b.robust == a.robust) {
    EXPECT_GE(b.utility, a.utility);
  }
}

TEST(Planner, SameSeedSamePlanOtherSeedOtherPlan) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = corner_scene();
  const Goal goal = parse_goal("right_of(a, b)", scene);
  PlanOptions opt;
  const Plan x = planner.plan(scene, goal, opt);
  Planner other(model);  // a fresh planner too
  const Plan y = other.plan(scene, goal, opt);
  ASSERT_EQ(x.pushes.size(), y.pushes.size());
  ASSERT_FALSE(x.pushes.empty());
  EXPECT_EQ(std::memcmp(&x.pushes[0].push, &y.pushes[0].push, sizeof(Push)), 0);
  EXPECT_EQ(x.utility, y.utility);
  EXPECT_EQ(plan_to_json(x, scene, goal, planner.setup()).substr(0, 400),
            plan_to_json(y, scene, goal, other.setup()).substr(0, 400));
  opt.seed = 2;
  const Plan z = planner.plan(scene, goal, opt);
  ASSERT_FALSE(z.pushes.empty());
  EXPECT_NE(std::memcmp(&x.pushes[0].push, &z.pushes[0].push, sizeof(Push)), 0);
}

TEST(Planner, KeepsOtherObjectsPut) {
  SlideModel model;
  Planner planner(model);
  // c sits 3 cm below a: pushing a down far enough would shove c.
  Scene scene = corner_scene();
  scene.objects.push_back(box("c", 0.12, 0.03, 0.1, 0.08, 0.1));
  const Goal goal = parse_goal("right_of(a, b)", scene);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PlanOptions opt;
    opt.seed = seed;
    const Plan plan = planner.plan(scene, goal, opt);
    ASSERT_TRUE(plan.satisfied);
    ASSERT_EQ(plan.result.stay_put.size(), 2u);  // b and c
    for (const StayPutResult& s : plan.result.stay_put) EXPECT_TRUE(s.ok);
    expect_replay_satisfies(plan, scene, goal);
  }
}

TEST(Planner, ChainsPushesWhenOneIsTooShort) {
  SlideModel model;
  Planner planner(model);
  // Gap 0.28 m; near needs <= 0.10, and one push moves a box at most 0.115 m.
  const Scene scene = {{box("a", 0.38, 0, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}};
  const Goal goal = parse_goal("near(a, b)", scene);
  PlanOptions opt;
  opt.max_pushes = 1;
  const Plan one = planner.plan(scene, goal, opt);
  EXPECT_FALSE(one.satisfied);
  EXPECT_LE(one.pushes.size(), 1u);  // the best attempt, marked unsatisfied
  opt.max_pushes = 3;
  const Plan plan = planner.plan(scene, goal, opt);
  ASSERT_TRUE(plan.satisfied);
  EXPECT_EQ(plan.pushes.size(), 2u);
  expect_replay_satisfies(plan, scene, goal);
  expect_counts_add_up(plan.filtered);
}

// a boxed in by walls above and below, c 1 cm to its right, b far behind-left: a must move
// right by 4 cm, which shoves c more than 2 cm unless c is pushed out of the way first.
struct BlockedCase {
  Scene scene = {
      {box("a", 0, 0, 0.1, 0.1, 0.1), box("b", -0.30, 0.34, 0.06, 0.06, 0.06), box("c", 0.10, 0.03, 0.08, 0.08, 0.08)}};
  PlannerSetup setup;
  BlockedCase() {
    setup.obstacles.boxes = {box("upper", -0.175, 0.135, 0.45, 0.13, 0.2),
                             box("lower", -0.175, -0.135, 0.45, 0.13, 0.2)};
  }
};

TEST(Planner, PushesABlockerAsideFirst) {
  BlockedCase c;
  SlideModel model;
  Planner planner(model, c.setup);
  const Goal goal = parse_goal("right_of(a, b)", c.scene);
  PlanOptions opt;
  opt.max_pushes = 1;
  EXPECT_FALSE(planner.plan(c.scene, goal, opt).satisfied);
  opt.max_pushes = 2;
  const Plan plan = planner.plan(c.scene, goal, opt);
  ASSERT_TRUE(plan.satisfied);
  ASSERT_EQ(plan.pushes.size(), 2u);
  EXPECT_EQ(plan.pushes[0].target, 2);  // c first
  EXPECT_EQ(plan.pushes[1].target, 0);  // then a
  expect_replay_satisfies(plan, c.scene, goal);
  EXPECT_GT(plan.filtered.start_collision, 0);
}

TEST(Planner, TheBlockedExampleFileNeedsAClearingPush) {
  // The same situation from examples/, with one wall as an OBJ mesh.
  const PlanningScene ps = load_planning_scene("examples/blocked_box.json");
  ASSERT_EQ(ps.obstacles.meshes.size(), 1u);
  PlannerSetup setup;
  setup.obstacles = ps.obstacles;
  setup.reachable = *ps.reachable;
  SlideModel model;
  Planner planner(model, setup);
  Goal goal = parse_goal("right_of(brown_box, orange_box)", ps.scene);
  goal.frame = ps.frame;
  const Plan plan = planner.plan(ps.scene, goal);
  ASSERT_TRUE(plan.satisfied);
  ASSERT_EQ(plan.pushes.size(), 2u);
  EXPECT_EQ(ps.scene.objects[plan.pushes[0].target].name, "green_box");
  expect_replay_satisfies(plan, ps.scene, goal);
}

TEST(Planner, ReplanningKeepsTheTasksOriginForStayPut) {
  SlideModel model;
  Planner planner(model);
  const Scene initial = corner_scene();
  Scene now = initial;
  now.objects.push_back(box("c", -0.3, 0.0, 0.08, 0.08, 0.08));
  Scene start = now;
  start.objects[2].position[1] += 0.03;  // an earlier push already moved c by 3 cm
  const Goal goal = parse_goal("right_of(a, b)", now);
  // Against the task's origin c has moved too far, whatever one push on a does ...
  PlanOptions one;
  one.max_pushes = 1;
  const Plan blocked = planner.plan(now, goal, one, {&start, {}});
  EXPECT_FALSE(blocked.satisfied);
  ASSERT_EQ(blocked.result.stay_put.size(), 2u);
  EXPECT_NEAR(blocked.result.stay_put[1].moved, 0.03, 1e-12);
  // ... unless the earlier push was aimed at c on purpose.
  const Plan free = planner.plan(now, goal, one, {&start, {0, 0, 1}});
  EXPECT_TRUE(free.satisfied);
  EXPECT_EQ(free.result.stay_put.size(), 1u);
  EXPECT_THROW(planner.plan(now, goal, {}, {&initial, {}}), Error);  // object counts differ
}

TEST(Planner, NeverPredictsAnObjectIntoAnObstacle) {
  SlideModel model;
  PlannerSetup setup;
  setup.obstacles.boxes = {box("wall", 0.10, 0, 0.04, 0.6, 0.2)};  // 3 cm right of a
  Planner planner(model, setup);
  const Scene scene = {{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.3, 0, 0.1, 0.1, 0.1)}};
  const Goal goal = parse_goal("near(a, b)", scene);  // needs a through the wall
  PlanOptions opt;
  opt.max_pushes = 1;
  const Plan plan = planner.plan(scene, goal, opt);
  EXPECT_FALSE(plan.satisfied);
  EXPECT_GT(plan.filtered.predicted_into_obstacle, 0);
  for (const PlannedPush& p : plan.pushes) EXPECT_LT(p.predicted.objects[0].position[0] + 0.05, 0.08);
}

TEST(Planner, ReachableRegionBoundsEveryPush) {
  SlideModel model;
  PlannerSetup setup;
  setup.reachable = {{-0.2, 0.0}, {0.4, 0.5}};
  Planner planner(model, setup);
  const Scene scene = corner_scene();
  const Plan plan = planner.plan(scene, parse_goal("right_of(a, b)", scene));
  ASSERT_TRUE(plan.satisfied);
  EXPECT_GT(plan.filtered.outside_reach, 0);
  for (const PlannedPush& p : plan.pushes) {
    for (const Vec3& q : {p.start, p.push.endpoint}) {
      EXPECT_GE(q[0], -0.2);
      EXPECT_LE(q[0], 0.4);
      EXPECT_GE(q[1], 0.0);
      EXPECT_LE(q[1], 0.5);
    }
  }
}

TEST(Planner, AGoalThatHoldsNeedsNoPush) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = corner_scene();
  const Plan plan = planner.plan(scene, parse_goal("behind(a, b) and near(a, b)", scene));
  EXPECT_TRUE(plan.satisfied);
  EXPECT_TRUE(plan.pushes.empty());
  EXPECT_EQ(model.batches, 0);
}

TEST(Planner, BadArgumentsAreErrors) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = corner_scene();
  Goal goal = parse_goal("right_of(a, b)", scene);
  PlanOptions opt;
  opt.max_pushes = 0;
  EXPECT_THROW(planner.plan(scene, goal, opt), Error);
  opt = {};
  opt.candidates = 0;
  EXPECT_THROW(planner.plan(scene, goal, opt), Error);
  goal.relations[0].reference = 5;
  EXPECT_THROW(planner.plan(scene, goal, {}), Error);
  goal = parse_goal("right_of(a, b)", scene);
  goal.frame.right = {0, 0, 1};
  EXPECT_THROW(planner.plan(scene, goal, {}), Error);
  Scene bad = scene;
  bad.objects[0].rotation[0] = 2;
  EXPECT_THROW(planner.plan(bad, parse_goal("right_of(a, b)", scene), {}), Error);
  PlannerSetup setup;
  setup.pusher.width = -1;
  EXPECT_THROW(Planner(model, setup), Error);
}

// An outcome model with a small object limit that counts its calls.
class SmallModel final : public PushOutcomeModel {
 public:
  void predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) override {
    ++calls;
    out.assign(pushes.size(), scene);
  }
  void predict(std::span<const Scene> scenes, std::span<const Push>, std::vector<Scene>& out) override {
    ++calls;
    out.assign(scenes.begin(), scenes.end());
  }
  std::size_t max_objects() const override { return 2; }
  void set_pusher(const Pusher& pusher) override { pushers.push_back(pusher); }
  int calls = 0;
  std::vector<Pusher> pushers;  // every set_pusher
};

// The planner tells its outcome model the setup's pusher before planning and on every new setup;
// a setup the planner refuses does not reach the model.
TEST(Planner, TellsTheOutcomeModelItsPusher) {
  SmallModel model;
  PlannerSetup setup;
  setup.pusher.width = 0.065;
  Planner planner(model, setup);
  ASSERT_EQ(model.pushers.size(), 1u);
  EXPECT_EQ(model.pushers[0].width, 0.065);
  setup.pusher.depth = 0.045;
  planner.set_setup(setup);
  ASSERT_EQ(model.pushers.size(), 2u);
  EXPECT_EQ(model.pushers[1].depth, 0.045);
  PlannerSetup bad = setup;
  bad.pusher.width = -1;
  EXPECT_THROW(planner.set_setup(bad), Error);
  EXPECT_EQ(model.pushers.size(), 2u);

  // The learned model with pusher inputs gets it as Predictor::set_pusher (width, length as depth):
  // a setup pusher it cannot take (over 1 m wide) is refused.
  Architecture a = test::small_architecture(8, 2);
  a.set_pusher_inputs(true);
  PlannerSetup huge;
  huge.pusher.width = 1.5;
  EXPECT_THROW(Planner(Model(ModelParams::random(a, 4)), huge), Error);
  EXPECT_NO_THROW(Planner(Model(ModelParams::random(test::small_architecture(8, 2), 4)), huge));
}

TEST(Planner, RefusesMoreObjectsThanTheModelTakesBeforeAnyWork) {
  SmallModel model;
  Planner planner(model);
  Scene three = corner_scene();
  three.objects.push_back(box("c", 0.5, 0.5, 0.1, 0.1, 0.1));
  try {
    planner.plan(three, parse_goal("right_of(a, b)", three), {});
    FAIL() << "3 objects accepted by a model of at most 2";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "plan: scene has 3 objects, more than the outcome model's limit of 2 (PredictorOptions::max_objects)");
  }
  EXPECT_EQ(model.calls, 0);
  const Scene two = corner_scene();
  (void)planner.plan(two, parse_goal("right_of(a, b)", two), {});
  EXPECT_GT(model.calls, 0);
}

TEST(Trajectory, WaypointsAndTheDefaultScorersArmChoice) {
  SlideModel model;
  Planner planner(model);
  const Scene scene = {{box("a", 0.35, 0.0, 0.1, 0.1, 0.1), box("b", -0.35, 0.0, 0.1, 0.1, 0.1)}};
  const Push push{{0, 1, 0}, {0.35, 0.0, 0.065}};
  const Trajectory t = planner.trajectory(scene, 0, push);
  ASSERT_EQ(t.waypoints.size(), 5u);
  const Vec3 start = push_start(scene.objects[0], push, planner.setup().pusher);
  EXPECT_EQ(t.waypoints[0], planner.setup().hand_home);
  EXPECT_EQ(t.waypoints[1], start);
  EXPECT_EQ(t.waypoints[2], push.endpoint);
  EXPECT_EQ(t.waypoints[3], start);
  EXPECT_EQ(t.waypoints[4], planner.setup().hand_home);
  ASSERT_GE(t.arm, 0);
  EXPECT_EQ(planner.setup().arms[t.arm].name, "right");
  EXPECT_GE(t.hand_yaw, -M_PI / 2 - 1e-12);
  EXPECT_LE(t.hand_yaw, M_PI / 2 + 1e-12);
  EXPECT_EQ(planner.setup().arms[planner.trajectory(scene, 1, {{0, 1, 0}, {-0.35, 0.0, 0.065}}).arm].name, "left");
  // Out of every arm's reach: no arm.
  const Scene far = {{box("a", 3.0, 0.0, 0.1, 0.1, 0.1)}};
  EXPECT_EQ(planner.trajectory(far, 0, {{0, 1, 0}, {3.0, 0.0, 0.065}}).arm, -1);
}

// An integrator's scorer: prefers the second arm turned fully left.
class LeftTurnScorer final : public ArmYawScorer {
 public:
  double score(const Arm& arm, std::span<const Vec3> waypoints, const Push&, double hand_yaw) const override {
    EXPECT_EQ(waypoints.size(), 2u);
    return (arm.name == "left" ? 1.0 : 0.0) + hand_yaw;
  }
};

TEST(Trajectory, APluggedInScorerDecides) {
  SlideModel model;
  PlannerSetup setup;
  setup.scorer = std::make_shared<LeftTurnScorer>();
  Planner planner(model, setup);
  const Scene scene = {{box("a", 0.35, 0.0, 0.1, 0.1, 0.1)}};
  const Trajectory t = planner.trajectory(scene, 0, {{0, 1, 0}, {0.35, 0.0, 0.065}});
  EXPECT_EQ(planner.setup().arms[t.arm].name, "left");
  EXPECT_NEAR(t.hand_yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(t.arm_score, 1.0 + M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace pushgn

namespace pushgn {
namespace {

// PlanOptions::noise_samples: no copies without pose noise; with it, every candidate is predicted
// from each copy too (one more batch per expansion) and the candidates drawn are the same.
TEST(Planner, NoisyCopiesCostTheirShareAndChangeNothingWithoutNoise) {
  const Scene scene = corner_scene();
  const Goal goal = parse_goal("right_of(a, b)", scene);
  PlanOptions opt;
  opt.max_pushes = 1;
  opt.refine_rounds = 0;
  opt.extra_rounds = 0;
  long long predicted = 0;  // scenes the model predicted in the last run
  const auto run = [&](const PlanOptions& o, int& batches) {
    SlideModel model;
    Planner planner(model);
    Plan plan = planner.plan(scene, goal, o);
    batches = model.batches;
    predicted = model.scenes;
    return plan;
  };
  int plain_batches = 0, quiet_batches = 0, noisy_batches = 0;
  const Plan plain = run(opt, plain_batches);
  const long long plain_predicted = predicted;
  PlanOptions quiet = opt;
  quiet.noise_samples = 4;  // and no noise
  const Plan q = run(quiet, quiet_batches);
  ASSERT_TRUE(plain.satisfied);
  ASSERT_EQ(q.pushes.size(), plain.pushes.size());
  EXPECT_EQ(std::memcmp(&q.pushes[0].push, &plain.pushes[0].push, sizeof(Push)), 0);
  EXPECT_EQ(quiet_batches, plain_batches);
  EXPECT_EQ(q.filtered.predicted, plain.filtered.predicted);

  PlanOptions noisy = opt;
  noisy.noise_samples = 4;
  noisy.pose_noise_m = 0.002;
  noisy.pose_noise_deg = 1;
  const Plan n = run(noisy, noisy_batches);
  EXPECT_EQ(predicted, 5 * plain_predicted);
  // The same candidates sampled and filtered (FilterCounts counts candidates, not copies); one
  // more model batch per expansion, with 4 copies of every candidate.
  EXPECT_EQ(n.filtered.sampled, plain.filtered.sampled);
  EXPECT_EQ(n.filtered.predicted, plain.filtered.predicted);
  expect_counts_add_up(n.filtered);
  EXPECT_EQ(noisy_batches, 2 * plain_batches);
  EXPECT_EQ(n.expansions, 2 * plain.expansions);
  // A wide goal survives 2 mm of noise; the plan reported is the nominal prediction.
  ASSERT_TRUE(n.satisfied);
  expect_replay_satisfies(n, scene, goal);
  noisy.pose_noise_m = -1;
  EXPECT_THROW(run(noisy, noisy_batches), Error);
  noisy.pose_noise_m = 0.002;
  noisy.noise_samples = 65;
  EXPECT_THROW(run(noisy, noisy_batches), Error);
}

// Under pose noise a push ranks as a (robust) success only if it is one from every copy: a goal
// that needs the pusher placed within a few centimetres has no such push when the boxes may be
// 10 cm from where they seem, and keeps one at 1 mm.
TEST(Planner, UnderNoiseAPushMustSucceedFromEveryCopy) {
  // Gap 0.18 m; near needs <= 0.10, and one push moves a box at most 0.115 m.
  const Scene scene = {{box("a", 0.28, 0, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}};
  const Goal goal = parse_goal("near(a, b)", scene);
  ASSERT_FALSE(evaluate_goal(scene, scene, goal).satisfied);
  PlanOptions opt;
  opt.max_pushes = 1;
  SlideModel model;
  Planner planner(model);
  const Plan plain = planner.plan(scene, goal, opt);
  ASSERT_TRUE(plain.satisfied);
  ASSERT_TRUE(plain.robust);
  opt.noise_samples = 8;
  opt.pose_noise_m = 0.1;
  // No push succeeds from every copy; the plan is still the best bet, a nominal success (the
  // robot acts on it), not a push that fails as seen.
  const Plan wide = planner.plan(scene, goal, opt);
  EXPECT_FALSE(wide.robust);
  EXPECT_TRUE(wide.satisfied);
  ASSERT_EQ(wide.pushes.size(), 1u);
  expect_replay_satisfies(wide, scene, goal);
  opt.pose_noise_m = 0.001;
  const Plan small = planner.plan(scene, goal, opt);
  EXPECT_TRUE(small.satisfied);
  EXPECT_TRUE(small.robust);
}

// Among outcomes that fail under pose noise, a nominal success ranks first, then the one failing
// in fewer of the noisy copies, then the smaller violation; without copies (nominal failures
// failing once) the order is violation's alone.
TEST(Planner, UnderNoiseFailuresRankByNominalThenFailingCopies) {
  const auto failed = [](bool nominal, int failing, double violation) {
    detail::Outcome o;
    o.nominal = nominal;
    o.failing = failing;
    o.violation = violation;
    return o;
  };
  EXPECT_TRUE(detail::better(failed(true, 3, 2.0), failed(false, 1, 0.1)));
  EXPECT_FALSE(detail::better(failed(false, 1, 0.1), failed(true, 3, 2.0)));
  EXPECT_TRUE(detail::better(failed(true, 1, 2.0), failed(true, 3, 0.1)));
  EXPECT_TRUE(detail::better(failed(false, 1, 0.1), failed(false, 1, 0.2)));
  detail::Outcome success;
  success.satisfied = success.nominal = true;
  EXPECT_TRUE(detail::better(success, failed(true, 1, 0.0)));
}

// Under pose noise a goal that holds on the scene as seen, but by 5 mm, holds already only if it
// holds from every noisy copy too: with 1 cm of noise the planner pushes the subject closer (a
// plan that holds from every copy); with 20 cm no push holds from all copies and the plan is to
// stay (satisfied as seen, not robust); without noise there is nothing to do.
TEST(Planner, UnderNoiseAGoalHoldingByAHairIsPlannedOn) {
  const Scene scene = {{box("a", 0.195, 0, 0.1, 0.1, 0.1), box("b", 0, 0, 0.1, 0.1, 0.1)}};  // gap 0.095
  const Goal goal = parse_goal("near(a, b)", scene);
  ASSERT_TRUE(evaluate_goal(scene, scene, goal).satisfied);
  PlanOptions opt;
  opt.max_pushes = 1;
  SlideModel model;
  Planner planner(model);
  const Plan plain = planner.plan(scene, goal, opt);
  EXPECT_TRUE(plain.satisfied);
  EXPECT_TRUE(plain.pushes.empty());
  EXPECT_EQ(plain.expansions, 0);

  opt.noise_samples = 8;
  opt.pose_noise_m = 0.01;
  const Plan pushed = planner.plan(scene, goal, opt);
  ASSERT_TRUE(pushed.satisfied);
  ASSERT_EQ(pushed.pushes.size(), 1u);
  EXPECT_EQ(pushed.pushes[0].target, 0);
  expect_replay_satisfies(pushed, scene, goal);
  const double gap = pushed.pushes[0].predicted.objects[0].position[0] - 0.1;
  EXPECT_LT(gap, 0.095 - 0.02) << "the push must buy a margin of the order of the noise";

  opt.pose_noise_m = 0.2;
  const Plan stay = planner.plan(scene, goal, opt);
  EXPECT_TRUE(stay.satisfied);
  EXPECT_FALSE(stay.robust);
  EXPECT_TRUE(stay.pushes.empty());
  EXPECT_GT(stay.expansions, 0);
}

// Planners on one shared Model (the learned model's packing shared, the default process-wide
// pool), used at once from four threads: each plan is the one a lone planner makes. Run under
// ThreadSanitizer in CI (scripts/test.sh --tsan).
TEST(Planner, ConcurrentPlannersOnOneModelAgree) {
  const Model model(ModelParams::random(Architecture::paper(), 41));
  const Scene scene = corner_scene();
  const Goal goal = parse_goal("right_of(a, b)", scene);
  PlanOptions opt;
  opt.max_pushes = 1;
  // The plan without its timings.
  auto json = [&](Planner& planner) {
    Plan plan = planner.plan(scene, goal, opt);
    plan.time_ms = {};
    return plan_to_json(plan, scene, goal, planner.setup());
  };
  Planner lone(model);
  const std::string want = json(lone);
  std::vector<std::string> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Planner planner(model);
      for (int r = 0; r < 2; ++r) got[static_cast<std::size_t>(t)] = json(planner);
    });
  }
  for (std::thread& th : threads) th.join();
  for (const std::string& g : got) EXPECT_EQ(g, want);
}

}  // namespace
}  // namespace pushgn
