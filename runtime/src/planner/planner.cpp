// The Planner: what it keeps between calls (outcome model, setup, collision world), the checks of
// a call's inputs, and the per-call context the search runs in (planner/search.cpp).
#include <cmath>

#include "planner/collision_world.hpp"
#include "planner/plan_context.hpp"
#include "planner/relations.hpp"
#include "planner/search.hpp"
#include "planner/trajectory.hpp"
#include "pushgn/io.hpp"

namespace pushgn {

using detail::Clock;
using detail::ms_between;

namespace {

void check_options(const PlanOptions& o) {
  const auto in = [](long long v, long long lo, long long hi, const char* name) {
    if (v < lo || v > hi) {
      throw Error(std::string("plan: option ") + name + " = " + std::to_string(v) + " outside [" + std::to_string(lo) +
                  ", " + std::to_string(hi) + "]");
    }
  };
  in(o.candidates, 1, 100000, "candidates");
  in(o.max_pushes, 1, 5, "max_pushes");
  in(o.refine_rounds, 0, 20, "refine_rounds");
  in(o.extra_rounds, 0, 20, "extra_rounds");
  in(o.refine_candidates, 1, 100000, "refine_candidates");
  in(o.elite, 1, 100000, "elite");
  in(o.beam_width, 1, 64, "beam_width");
  in(o.clearing_width, 0, 64, "clearing_width");
  in(o.noise_samples, 0, 64, "noise_samples");
  for (double v :
       {o.weight_disturbance, o.weight_length, o.robust_margin_deg, o.robust_margin_m, o.robust_stay_fraction}) {
    if (!std::isfinite(v) || v < 0) throw Error("plan: weights and robustness margins must be finite and >= 0");
  }
  if (!(o.pose_noise_m >= 0 && o.pose_noise_m <= 1) || !(o.pose_noise_deg >= 0 && o.pose_noise_deg <= 180)) {
    throw Error("plan: pose_noise_m must be in [0, 1] m and pose_noise_deg in [0, 180] deg");
  }
}

// Throws Error for an impossible setup; returns its obstacles for the collision world.
const Obstacles& checked_obstacles(const PlannerSetup& s) {
  const Pusher& p = s.pusher;
  for (double v : {p.width, p.depth, p.height}) {
    if (!(v > 0) || !std::isfinite(v)) throw Error("planner: pusher sizes must be finite and > 0");
  }
  if (!(p.clearance >= 0) || !(p.approach >= 0) || !std::isfinite(p.clearance) || !std::isfinite(p.approach)) {
    throw Error("planner: pusher clearance and approach must be finite and >= 0");
  }
  const ReachRegion& r = s.reachable;
  if (!(r.min[0] < r.max[0]) || !(r.min[1] < r.max[1])) throw Error("planner: reachable region min must be below max");
  for (std::size_t i = 0; i < s.obstacles.boxes.size(); ++i)
    validate_object(s.obstacles.boxes[i], "planner: obstacle box " + std::to_string(i));
  return s.obstacles;
}

}  // namespace

struct Planner::Impl {
  std::unique_ptr<PushOutcomeModel> owned;
  PushOutcomeModel* model = nullptr;
  PlannerSetup setup;
  std::shared_ptr<const ArmYawScorer> scorer;
  detail::CollisionWorld world;
  detail::PlanBuffers buffers;  // capacity reused by the next call; no state of a call

  Impl(PushOutcomeModel* m, PlannerSetup s) : model(m), setup(std::move(s)), world(checked_obstacles(setup)) {
    scorer = setup.scorer ? setup.scorer : std::make_shared<WorkspaceScorer>();
    model->set_pusher(setup.pusher);
  }
};

Planner::Planner(Model model, PlannerSetup setup) : Planner(std::move(model), std::move(setup), PredictorOptions{}) {}

Planner::Planner(Model model, PlannerSetup setup, const PredictorOptions& options) {
  auto owned = std::make_unique<PredictorOutcomeModel>(std::move(model), options);
  PushOutcomeModel* m = owned.get();
  impl_ = std::make_unique<Impl>(m, std::move(setup));
  impl_->owned = std::move(owned);
}

Planner::Planner(PushOutcomeModel& model, PlannerSetup setup)
    : impl_(std::make_unique<Impl>(&model, std::move(setup))) {}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

const PlannerSetup& Planner::setup() const { return impl_->setup; }

void Planner::set_setup(PlannerSetup setup) {
  detail::CollisionWorld world(checked_obstacles(setup));  // first: a throw changes nothing
  Impl& i = *impl_;
  i.model->set_pusher(setup.pusher);  // the last step that may throw
  i.scorer = setup.scorer ? setup.scorer : std::make_shared<WorkspaceScorer>();
  i.setup = std::move(setup);
  i.world = std::move(world);
}

Trajectory Planner::trajectory(const Scene& scene, int target, const Push& push) const {
  if (target < 0 || static_cast<std::size_t>(target) >= scene.objects.size())
    throw Error("trajectory: target index out of range");
  const Push p = validated_push(push, "trajectory: push");
  return detail::make_trajectory(impl_->setup, *impl_->scorer,
                                 push_start(scene.objects[target], p, impl_->setup.pusher), p);
}

Plan Planner::plan(const Scene& scene, const Goal& goal, const PlanOptions& options) {
  return plan(scene, goal, options, PlanOrigin{});
}

Plan Planner::plan(const Scene& scene, const Goal& goal_in, const PlanOptions& opt, const PlanOrigin& origin) {
  const auto t_start = Clock::now();
  check_options(opt);
  if (scene.objects.empty()) throw Error("plan: scene has no objects");
  if (const std::size_t limit = impl_->model->max_objects(); scene.objects.size() > limit) {
    throw Error("plan: scene has " + std::to_string(scene.objects.size()) + " objects, more than the outcome model's " +
                "limit of " + std::to_string(limit) + " (PredictorOptions::max_objects)");
  }
  impl_->model->check_object_count(scene.objects.size(), "plan: the scene");
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    validate_object(scene.objects[i], "plan: object " + std::to_string(i));
  detail::check_relations(goal_in, scene.objects.size(), "plan");
  if (origin.initial && origin.initial->objects.size() != scene.objects.size()) {
    throw Error("plan: the origin scene has " + std::to_string(origin.initial->objects.size()) +
                " objects, the scene " + std::to_string(scene.objects.size()));
  }
  if (origin.initial) {
    for (std::size_t i = 0; i < origin.initial->objects.size(); ++i)
      validate_object(origin.initial->objects[i], "plan: origin object " + std::to_string(i));
  }
  if (!origin.pushed.empty() && origin.pushed.size() != scene.objects.size()) {
    throw Error("plan: origin.pushed must have one entry per object");
  }
  Goal goal = goal_in;
  goal.frame = validated_frame(goal_in.frame, "plan");

  Impl& im = *impl_;
  // Stay-put compares with the scene the task started from.
  const Scene& initial = origin.initial ? *origin.initial : scene;
  detail::PlanContext ctx(*im.model, im.setup, *im.scorer, im.world, im.buffers, goal, opt, initial);
  Plan plan = detail::search(ctx, scene, origin.pushed);
  plan.filtered = ctx.counts;
  plan.expansions = ctx.expansions;
  ctx.timing.total = ms_between(t_start, Clock::now());
  plan.time_ms = ctx.timing;
  return plan;
}

}  // namespace pushgn
