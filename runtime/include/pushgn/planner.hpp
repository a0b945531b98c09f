// Goal-driven push planning: the sampling planner with cross-entropy refinement and multi-push
// beam search, its setup, options and plans (docs/planner.md). Includes every planner header:
// relations and goals (relations.hpp), planning scenes (planning_scene.hpp), outcome models
// (outcome_model.hpp), the pusher, arms and trajectories (pusher.hpp) and the observation filter
// (observation_filter.hpp).
//
//   pushgn::Planner planner(pushgn::Model::load("weights/pushgn-general-v3.pgnw"));
//   pushgn::PlanningScene ps = pushgn::load_planning_scene("examples/five_boxes.json");
//   pushgn::Goal goal = pushgn::parse_goal("right_of(brown_box, orange_box)", ps.scene);
//   goal.frame = ps.frame;
//   pushgn::Plan plan = planner.plan(ps.scene, goal);  // plan.pushes: what to execute, in order
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pushgn/model.hpp"
#include "pushgn/observation_filter.hpp"
#include "pushgn/outcome_model.hpp"
#include "pushgn/planning_scene.hpp"
#include "pushgn/pusher.hpp"
#include "pushgn/relations.hpp"
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// What the robot is and where it works; fixed for a Planner's life (built once).
struct PlannerSetup {
  Pusher pusher;
  Obstacles obstacles;
  ReachRegion reachable;
  std::vector<Arm> arms = default_arms();
  std::shared_ptr<const ArmYawScorer> scorer;  // null: WorkspaceScorer
  Vec3 hand_home{0.0, -0.35, 0.30};            // initial hand position of every trajectory
  int hand_yaw_steps = 13;                     // yaw candidates evenly in [-90, 90] deg
};

// Per-call options.
struct PlanOptions {
  int candidates = 200;   // per expansion (one model batch)
  int max_pushes = 3;     // 1..5
  int refine_rounds = 2;  // cross-entropy rounds after each expansion
  int refine_candidates = 100;
  int extra_rounds = 4;    // further rounds while no candidate is a robust predicted success
  int elite = 20;          // candidates the cross-entropy fit uses
  int beam_width = 3;      // partial plans that move the subjects, kept per depth
  int clearing_width = 2;  // partial plans that push another object out of the way
  std::uint64_t seed = 1;
  double weight_disturbance = 0.25;  // utility = margin - w_d * disturbance - w_l * push length
  double weight_length = 0.5;        // per metre of pusher travel
  // A predicted success is robust when it would survive a model error of this size: every
  // direction at least robust_margin_deg inside its sector, every near/apart gap robust_margin_m
  // inside its threshold, every stay-put object predicted within robust_stay_fraction of its
  // limits, and no two footprints overlapping by more than robust_margin_m. Robust successes rank
  // before the others.
  double robust_margin_deg = 5.0;
  double robust_margin_m = 0.01;
  double robust_stay_fraction = 0.5;
  // Perception error of the scene given to plan(), one standard deviation per box: metres in x
  // and in y, degrees about the vertical. With noise_samples > 0 and an error, every candidate
  // is also predicted from noise_samples copies of its scene with every box moved by a draw of
  // that error (the same draws for all candidates of a call, from seed), and the search ranks it
  // by its worst copy: a success only if it succeeds (and stays clear of obstacles) from each,
  // by its smallest utility; a goal holding on the given scene ends the plan only if it holds
  // from every copy too (else a push that makes it hold from all is searched for; none: no
  // pushes). Plan::satisfied stays the goal test on the chosen plan's nominal
  // prediction; Plan::robust is the worst copy's. A plan of several pushes shifts each node's
  // nominal scene (the noise is not carried through the plan). Costs (1 + noise_samples) times
  // the network work. 0: plan on the scene as given.
  double pose_noise_m = 0.0;
  double pose_noise_deg = 0.0;
  int noise_samples = 0;
};

// The noisy copies the planner's front ends (`pushgn plan --pose-noise`, Python's Planner.plan) ask
// for when given a pose noise and no count: the one statement of that default.
inline constexpr int kFrontEndNoiseSamples = 4;

// How many candidates each stage removed (summed over the plan's expansions).
struct FilterCounts {
  long long sampled = 0;
  long long outside_reach = 0;            // start or end outside the reachable region
  long long start_collision = 0;          // pusher start pose intersects an object or obstacle
  long long no_contact = 0;               // the pusher's path touches no object
  long long other_object_first = 0;       // the pusher would touch another object before the target
  long long obstacle_in_path = 0;         // the pusher's path crosses a static obstacle
  long long predicted = 0;                // sent to the model
  long long predicted_into_obstacle = 0;  // the model moves an object into a static obstacle
};

// One push of a plan.
struct PlannedPush {
  Push push;
  int target = 0;     // object the push is aimed at
  Vec3 start{};       // pusher centre where the push starts
  double length = 0;  // pusher travel from start to endpoint (m)
  Scene predicted;    // the scene after this push, as predicted
  Trajectory trajectory;
};

// Timing of one plan call, milliseconds.
struct PlanTiming {
  double total = 0, prefilter = 0, predict = 0, scoring = 0;
};

// A plan: the pushes to execute in order and why.
struct Plan {
  bool satisfied = false;           // the final predicted scene satisfies the goal
  bool robust = false;              // ... with the PlanOptions' robustness margins
  std::vector<PlannedPush> pushes;  // empty if the goal already holds or nothing was found
  GoalResult result;                // the goal on the final (predicted) scene
  FilterCounts filtered;
  PlanTiming time_ms;
  int expansions = 0;  // model batches
  double utility = 0;  // margin - weighted disturbance and length of the chosen plan
};

// Where a plan continues from, when a robot replans after executing some pushes: the scene the
// stay-put constraint compares with, and the objects earlier pushes moved on purpose.
struct PlanOrigin {
  const Scene* initial = nullptr;  // null: the scene being planned on
  std::vector<char> pushed;        // per object; empty: none
};

// Plans pushes with an outcome model. Not thread-safe (owns scratch state); one per thread.
class Planner {
 public:
  // Plans with the learned model (one Predictor owned by the planner).
  explicit Planner(Model model, PlannerSetup setup = {});
  // The same, the Predictor run with `options` (threads, precision, max_objects, allow_untrained_object_counts...).
  Planner(Model model, PlannerSetup setup, const PredictorOptions& options);
  // Plans with any outcome model; `model` must outlive the planner.
  explicit Planner(PushOutcomeModel& model, PlannerSetup setup = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  // Plans up to options.max_pushes pushes reaching the goal; same inputs and seed, same plan.
  Plan plan(const Scene& scene, const Goal& goal, const PlanOptions& options = {});
  // Plans the rest of a task after earlier pushes (stay-put against origin.initial).
  Plan plan(const Scene& scene, const Goal& goal, const PlanOptions& options, const PlanOrigin& origin);
  // The trajectory of a push on `target` of `scene` (arm and hand yaw chosen by the scorer).
  Trajectory trajectory(const Scene& scene, int target, const Push& push) const;
  // The setup the planner plans with.
  const PlannerSetup& setup() const;
  // Replaces the setup (obstacles, region, pusher, arms): only the collision scene is rebuilt;
  // the outcome model (packed weights, threads) stays. Throws Error on a bad setup, leaving the
  // planner as it was.
  void set_setup(PlannerSetup setup);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The plan as the JSON document of docs/planner.md ("satisfied", "pushes", "relations", ...).
std::string plan_to_json(const Plan& plan, const Scene& scene, const Goal& goal, const PlannerSetup& setup);

}  // namespace pushgn
#pragma GCC visibility pop
