// Closed-loop evaluation in MuJoCo (closed_loop_eval.hpp; docs/planner.md, "Evaluation").
#include "planner/closed_loop_eval.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <string_view>

#include "dataset/stats.hpp"
#include "planner/mujoco_outcome.hpp"
#include "planner/training_physics.hpp"

namespace pushgn::cli {
namespace {

using Clock = std::chrono::steady_clock;

// What a simulated result breaks: a relation, the stay-put constraint, or nothing.
std::string broken(const GoalResult& r) {
  for (const RelationResult& x : r.relations) {
    if (!x.holds) return "relation";
  }
  for (const StayPutResult& x : r.stay_put) {
    if (!x.ok) return "stay_put";
  }
  return "";
}

double smallest_margin(const GoalResult& r) {
  double m = 1e300;
  for (const RelationResult& x : r.relations) m = std::min(m, x.normalized_margin);
  return r.relations.empty() ? 0.0 : m;
}

// One line of a goal's state for --trace: each relation's normalised margin, and the stay-put
// object that moved most (by the larger fraction of its budget), e.g.
// "behind(box7, box1) +0.31; stay-put worst box3 0.4 cm 1.2 deg".
std::string goal_summary(const GoalResult& r, const Goal& goal, const Scene& scene) {
  std::string s;
  char buf[96];
  for (std::size_t i = 0; i < r.relations.size() && i < goal.relations.size(); ++i) {
    std::snprintf(buf, sizeof buf, " %+.3f%s", r.relations[i].normalized_margin,
                  r.relations[i].holds ? "" : " (fails)");
    s += (i ? ", " : "") + relation_to_string(goal.relations[i], scene) + buf;
  }
  const StayPutResult* worst = nullptr;
  const auto used = [&](const StayPutResult& x) {
    return std::max(x.moved / goal.thresholds.stay_move, x.turned_deg / goal.thresholds.stay_turn_deg);
  };
  for (const StayPutResult& x : r.stay_put) {
    if (!worst || used(x) > used(*worst)) worst = &x;
  }
  if (worst) {
    const Object& o = scene.objects[static_cast<std::size_t>(worst->object)];
    std::snprintf(buf, sizeof buf, " %.2f cm %.1f deg%s", worst->moved * 100, worst->turned_deg,
                  worst->ok ? "" : " (fails)");
    s += "; stay-put worst " + (o.name.empty() ? std::to_string(worst->object) : o.name) + buf;
  }
  return s;
}

// Plans, executes in MuJoCo and judges: closed loop (execute the first push, observe, replan with
// the pushes left) or open loop (execute the whole first plan). Plans that do not predict success
// are not executed: a robot would not act on them.
// With pose noise the planner sees each scene through observe(), fused with the earlier
// observations by an ObservationFilter unless `fuse` is off (the stay-put origin is the first
// observation, fused likewise), and decides from it whether the goal holds; MuJoCo executes on,
// and the result is judged on, the true poses.
TaskOutcome run_planner(Planner& planner, const EvalTask& task, const datagen::GeneratorConfig& config,
                        const PlanOptions& options, bool closed_loop, const PoseNoise& noise, bool fuse,
                        std::uint64_t seed, std::uint64_t index, std::FILE* trace, const char* method) {
  TaskOutcome o;
  const Scene& initial = task.scene;
  Scene now = initial;
  std::uint64_t observations = 0;
  // Without fusion the filter is told of no noise: it passes every observation through.
  ObservationFilter filter(fuse ? noise.position_m : 0.0, fuse ? noise.yaw_deg : 0.0);
  filter.observe(observe(initial, noise, seed, index, observations++));
  PlanOrigin origin{&filter.origin(), std::vector<char>(initial.objects.size(), 0)};
  std::vector<Push> pushes;
  std::vector<int> targets;
  for (int left = options.max_pushes; left > 0;) {
    PlanOptions opt = options;
    opt.max_pushes = left;
    const auto t0 = Clock::now();
    if (observations > 1) filter.observe(observe(now, noise, seed, index, observations));
    ++observations;
    const Plan plan = planner.plan(filter.scene(), task.goal, opt, origin);
    o.plan_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (trace) {
      std::fprintf(
          trace,
          "trace task %llu (%s), %d push%s left\n  as seen: %s\n  truly:   %s\n  plan: %s, %s, %zu push%s, predicted "
          "%s\n",
          static_cast<unsigned long long>(index), method, left, left == 1 ? "" : "es",
          goal_summary(evaluate_goal(filter.origin(), filter.scene(), task.goal, origin.pushed), task.goal, initial)
              .c_str(),
          goal_summary(evaluate_goal(initial, now, task.goal, origin.pushed), task.goal, initial).c_str(),
          plan.satisfied ? "satisfied" : "not satisfied", plan.robust ? "robust" : "not robust", plan.pushes.size(),
          plan.pushes.size() == 1 ? "" : "es", goal_summary(plan.result, task.goal, initial).c_str());
      if (plan.pushes.size() > 1) {  // what the next look will be compared with
        std::vector<char> moved = origin.pushed;
        moved[plan.pushes[0].target] = 1;
        std::fprintf(
            trace, "  its first push predicted: %s\n",
            goal_summary(evaluate_goal(filter.origin(), plan.pushes[0].predicted, task.goal, moved), task.goal, initial)
                .c_str());
      }
    }
    if (pushes.empty()) {  // the claim made before acting
      o.predicted = plan.satisfied;
      o.predicted_margin = smallest_margin(plan.result);
    }
    if (!plan.satisfied || plan.pushes.empty()) break;
    const std::size_t take = closed_loop ? 1 : plan.pushes.size();
    for (std::size_t k = 0; k < take; ++k) {
      pushes.push_back(plan.pushes[k].push);
      targets.push_back(plan.pushes[k].target);
      origin.pushed[plan.pushes[k].target] = 1;
    }
    filter.expect(plan.pushes[take - 1].predicted);
    left -= static_cast<int>(take);
    try {
      now = execute_pushes(task, config, pushes, targets, &o.fixture_hits);
    } catch (const Error&) {  // MuJoCo gave up on the executed plan: a failure of the plan
      o.pushes = static_cast<int>(pushes.size());
      o.failed = "simulation";
      return o;
    }
    // Whether to go on is the planner's call on the next observation (a plan without pushes when
    // the goal holds as seen), as on a robot: the true poses only judge the end.
  }
  o.pushes = static_cast<int>(pushes.size());
  const GoalResult result = evaluate_goal(initial, now, task.goal, origin.pushed);
  if (trace) {
    std::fprintf(trace, "trace task %llu (%s), the end after %d push%s\n  truly:   %s\n",
                 static_cast<unsigned long long>(index), method, o.pushes, o.pushes == 1 ? "" : "es",
                 goal_summary(result, task.goal, initial).c_str());
  }
  // A push that met a fixture fails the task, whatever became of the goal.
  o.success = result.satisfied && o.fixture_hits == 0;
  o.failed = o.fixture_hits > 0 ? "fixture" : broken(result);
  return o;
}

// The floor: up to K straight pushes, each towards the goal from where the subject actually is.
// Under pose noise it pushes from, and stops on, what it observes, as the planners do.
TaskOutcome heuristic(const EvalTask& task, const datagen::GeneratorConfig& config, int max_pushes,
                      const PoseNoise& noise, std::uint64_t seed, std::uint64_t index) {
  TaskOutcome o;
  const Pusher pusher = task.physics.pusher;
  std::vector<Push> pushes;
  std::vector<int> targets;
  std::vector<char> movable(task.scene.objects.size(), 0);
  Scene now = task.scene;
  const Scene first_seen = observe(task.scene, noise, seed, index, 0);
  for (int k = 0; k < max_pushes; ++k) {
    const Scene seen = k == 0 ? first_seen : observe(now, noise, seed, index, static_cast<std::uint64_t>(k));
    if (evaluate_goal(first_seen, seen, task.goal, movable).satisfied) break;  // as seen, like the planners
    int target = 0;
    pushes.push_back(heuristic_push(seen, task.goal, pusher, target));
    targets.push_back(target);
    movable[target] = 1;
    try {
      now = execute_pushes(task, config, pushes, targets, &o.fixture_hits);
    } catch (const Error&) {
      o.pushes = static_cast<int>(pushes.size());
      return o;
    }
  }
  o.pushes = static_cast<int>(pushes.size());
  o.success = evaluate_goal(task.scene, now, task.goal, movable).satisfied && o.fixture_hits == 0;
  return o;
}

}  // namespace

std::pair<double, double> wilson95(int k, int n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n), half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

void MethodStats::add(const TaskOutcome& o, bool feasible_task) {
  ++tasks;
  feasible += feasible_task;
  success += o.success;
  success_feasible += o.success && feasible_task;
  predicted += o.predicted;
  false_positive += o.predicted && !o.success;
  pushes += o.pushes;
  fixture_hits += o.fixture_hits;
  plan_ms.push_back(o.plan_ms);
}

nlohmann::json MethodStats::json() const {
  return {{"method", name},
          {"tasks", tasks},
          {"feasible", feasible},
          {"success", success},
          {"success_among_feasible", success_feasible},
          {"success_rate_feasible", feasible ? double(success_feasible) / feasible : 0.0},
          {"success_rate_feasible_ci95",
           {wilson95(success_feasible, feasible).first, wilson95(success_feasible, feasible).second}},
          {"predicted_success", predicted},
          {"predicted_but_failed", false_positive},
          {"pushes_executed", pushes},
          {"pushes_meeting_fixtures", fixture_hits},
          {"plan_ms_mean", mean(plan_ms)},
          {"plan_ms_median", median(plan_ms)}};
}

nlohmann::json TaskReport::json() const {
  nlohmann::json row = {{"task", task},
                        {"objects", objects},
                        {"fixtures", fixtures},
                        {"cylinders", cylinders},
                        {"lying_cylinders", lying},
                        {"goal", goal},
                        {"feasible", feasible},
                        {"oracle_pushes", oracle_pushes},
                        {"model",
                         {{"predicted", model.predicted},
                          {"predicted_margin", model.predicted_margin},
                          {"success", model.success},
                          {"failed", model.failed},
                          {"pushes", model.pushes},
                          {"pushes_meeting_fixtures", model.fixture_hits},
                          {"ms", model.plan_ms}}}};
  if (physics) {
    row["physics"] = {{"predicted", physics->predicted},
                      {"success", physics->success},
                      {"failed", physics->failed},
                      {"pushes", physics->pushes},
                      {"pushes_meeting_fixtures", physics->fixture_hits},
                      {"ms", physics->plan_ms}};
  }
  if (heuristic) {
    row["heuristic"] = {{"success", heuristic->success},
                        {"pushes", heuristic->pushes},
                        {"pushes_meeting_fixtures", heuristic->fixture_hits}};
  }
  return row;
}

namespace {

// Doubles travel as their bits: exact, and infinities and NaN included.
std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }
double from_bits(const nlohmann::json& j) { return std::bit_cast<double>(j.get<std::uint64_t>()); }

nlohmann::json outcome_transfer(const TaskOutcome& o) {
  return {o.predicted, o.success, o.pushes, o.fixture_hits, bits(o.plan_ms), bits(o.predicted_margin), o.failed};
}

TaskOutcome outcome_from_transfer(const nlohmann::json& j) {
  TaskOutcome o;
  o.predicted = j.at(0).get<bool>();
  o.success = j.at(1).get<bool>();
  o.pushes = j.at(2).get<int>();
  o.fixture_hits = j.at(3).get<int>();
  o.plan_ms = from_bits(j.at(4));
  o.predicted_margin = from_bits(j.at(5));
  o.failed = j.at(6).get<std::string>();
  return o;
}

}  // namespace

std::string TaskReport::serialize() const {
  nlohmann::json j = {{"task", task},
                      {"objects", objects},
                      {"fixtures", fixtures},
                      {"cylinders", cylinders},
                      {"lying", lying},
                      {"goal", goal},
                      {"feasible", feasible},
                      {"oracle_pushes", oracle_pushes},
                      {"model", outcome_transfer(model)},
                      {"simulated", simulated},
                      {"simulations_given_up", simulations_given_up}};
  if (physics) j["physics"] = outcome_transfer(*physics);
  if (heuristic) j["heuristic"] = outcome_transfer(*heuristic);
  return j.dump();
}

TaskReport TaskReport::deserialize(const std::string& text) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    TaskReport r;
    r.task = j.at("task").get<long long>();
    r.objects = j.at("objects").get<std::size_t>();
    r.fixtures = j.at("fixtures").get<std::size_t>();
    r.cylinders = j.at("cylinders").get<std::size_t>();
    r.lying = j.at("lying").get<std::size_t>();
    r.goal = j.at("goal").get<std::string>();
    r.feasible = j.at("feasible").get<bool>();
    r.oracle_pushes = j.at("oracle_pushes").get<std::size_t>();
    r.model = outcome_from_transfer(j.at("model"));
    if (j.contains("physics")) r.physics = outcome_from_transfer(j.at("physics"));
    if (j.contains("heuristic")) r.heuristic = outcome_from_transfer(j.at("heuristic"));
    r.simulated = j.at("simulated").get<long long>();
    r.simulations_given_up = j.at("simulations_given_up").get<long long>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("evalplan: a task report that does not read back: ") + e.what());
  }
}

struct ClosedLoopEvaluation::Impl {
  EvalPlanSettings settings;
  datagen::GeneratorConfig config;
  PlanOptions options, oracle_options, model_options;
  PlannerSetup setup;
  PredictorOutcomeModel outcomes;
  Planner model_planner;
  MethodStats model, physics, floor;
  int feasible = 0;
  long long simulated = 0, simulation_failures = 0;  // of the MuJoCo outcome model's pushes

  Impl(Model learned, const EvalPlanSettings& s, const datagen::GeneratorConfig& c, const PlannerSetup& setup_)
      : settings(s), config(c), setup(setup_), outcomes(std::move(learned), s.run), model_planner(outcomes, setup) {}
};

namespace {

EvalPlanSettings checked(EvalPlanSettings s) {
  if (s.max_pushes < 1 || s.max_pushes > 5) throw Error("closed-loop evaluation: max pushes must be in 1..5");
  if (s.candidates < 1 || s.candidates > 100000) throw Error("closed-loop evaluation: candidates must be in 1..100000");
  if (s.noise_samples < 0) throw Error("closed-loop evaluation: noise samples must be >= 0");
  if (s.noise_samples > 0 && !s.noise.any())
    throw Error("closed-loop evaluation: noise samples need pose noise (or the noisy family)");
  return s;
}

datagen::GeneratorConfig simulation_config(const Model& learned, const EvalPlanSettings& s) {
  datagen::GeneratorConfig config;
  // The model is checked in the physics it learned, unless asked otherwise.
  config.physics.elliptic_cones = s.elliptic_cones.value_or(
      trained_on_elliptic_cones(learned.params().metadata_json).value_or(config.physics.elliptic_cones));
  if (s.family == TaskFamily::shapes) config.settle.max_time = kShapesSettleTime;
  return config;
}

PlannerSetup planner_setup(const datagen::GeneratorConfig& config) {
  PlannerSetup setup;
  setup.pusher = config.pusher;
  setup.reachable = {{-2.0, -2.0}, {2.0, 2.0}};  // the evaluation has no robot: everything is in reach
  return setup;
}

}  // namespace

ClosedLoopEvaluation::ClosedLoopEvaluation(Model learned, const EvalPlanSettings& settings) {
  const EvalPlanSettings s = checked(settings);
  if (s.family == TaskFamily::shapes && !learned.architecture().shape_inputs) {
    throw Error("the shapes family has cylinders, and this model reads boxes only (it has no shape inputs)");
  }
  const datagen::GeneratorConfig config = simulation_config(learned, s);
  impl_ = std::make_unique<Impl>(std::move(learned), s, config, planner_setup(config));
  Impl& m = *impl_;
  m.options.max_pushes = s.max_pushes;
  m.options.candidates = s.candidates;
  m.options.refine_candidates = std::max(1, m.options.candidates / 2);
  m.oracle_options = m.options;
  m.oracle_options.refine_rounds = 0;
  m.model_options = m.options;  // the model's planner only is told the noise
  m.model_options.noise_samples = s.noise_samples;
  m.model_options.pose_noise_m = s.noise.position_m;
  m.model_options.pose_noise_deg = s.noise.yaw_deg;
  m.model.name = "model", m.physics.name = "physics", m.floor.name = "heuristic";
}

ClosedLoopEvaluation::~ClosedLoopEvaluation() = default;

TaskReport ClosedLoopEvaluation::run(long long t, std::FILE* trace) {
  Impl& m = *impl_;
  const EvalPlanSettings& s = m.settings;
  const EvalTask task = make_task(m.config, s.family, s.seed, static_cast<std::uint64_t>(t));
  TaskReport r;
  r.task = t;
  r.objects = task.scene.objects.size();
  for (const Object& o : task.scene.objects) {
    if (o.shape != ShapeKind::cylinder) continue;
    ++r.cylinders;
    r.lying += std::string_view(data::shape_pose(o)) == "lying cylinder";
  }
  r.fixtures = task.obstacles.boxes.size() + task.obstacles.meshes.size();
  r.goal = goal_to_string(task.goal, task.scene);
  MujocoOutcomeModel mujoco(task.physics, m.config.settle, m.config.shortcuts, task.fixtures);
  PlannerSetup task_setup = m.setup;
  task_setup.obstacles = task.obstacles;
  if (s.family == TaskFamily::obstacles) m.model_planner.set_setup(task_setup);
  Planner physics_planner(mujoco, task_setup);
  PlanOptions o = m.oracle_options;
  o.seed = static_cast<std::uint64_t>(t) + 1;
  const Plan oracle = physics_planner.plan(task.scene, task.goal, o);
  r.feasible = oracle.satisfied;
  r.oracle_pushes = oracle.pushes.size();

  PlanOptions mo = m.model_options;
  mo.seed = o.seed;
  r.model = run_planner(m.model_planner, task, m.config, mo, s.closed_loop, s.noise, s.fuse, s.seed,
                        static_cast<std::uint64_t>(t), trace, "model");
  if (s.physics) {
    PlanOptions po = m.options;
    po.seed = o.seed;
    r.physics = run_planner(physics_planner, task, m.config, po, s.closed_loop, s.noise, s.fuse, s.seed,
                            static_cast<std::uint64_t>(t), trace, "physics");
  }
  if (s.heuristic) {
    r.heuristic = heuristic(task, m.config, s.max_pushes, s.noise, s.seed, static_cast<std::uint64_t>(t));
  }
  r.simulated = mujoco.simulated();
  r.simulations_given_up = mujoco.failed();
  add(r);
  return r;
}

void ClosedLoopEvaluation::add(const TaskReport& r) {
  Impl& m = *impl_;
  m.feasible += r.feasible;
  m.model.add(r.model, r.feasible);
  if (r.physics) m.physics.add(*r.physics, r.feasible);
  if (r.heuristic) m.floor.add(*r.heuristic, r.feasible);
  m.simulated += r.simulated;
  m.simulation_failures += r.simulations_given_up;
}

const EvalPlanSettings& ClosedLoopEvaluation::settings() const { return impl_->settings; }
const MethodStats& ClosedLoopEvaluation::model_stats() const { return impl_->model; }
const MethodStats& ClosedLoopEvaluation::physics_stats() const { return impl_->physics; }
const MethodStats& ClosedLoopEvaluation::heuristic_stats() const { return impl_->floor; }
int ClosedLoopEvaluation::feasible() const { return impl_->feasible; }
long long ClosedLoopEvaluation::simulated() const { return impl_->simulated; }
long long ClosedLoopEvaluation::simulations_given_up() const { return impl_->simulation_failures; }
nlohmann::json ClosedLoopEvaluation::json(long long first, long long tasks, nlohmann::json rows) const {
  const EvalPlanSettings& s = impl_->settings;
  nlohmann::json doc = {{"tasks", tasks},
                        {"seed", static_cast<long long>(s.seed)},
                        {"first", first},
                        {"max_pushes", s.max_pushes},
                        {"closed_loop", s.closed_loop},
                        {"cone", cone()},
                        {"family", task_family_name(s.family)},
                        {"precision", precision_name(s.run.precision)},
                        {"mirror_average", s.run.mirror_average},
                        {"pose_noise", {{"position_m", s.noise.position_m}, {"yaw_deg", s.noise.yaw_deg}}},
                        {"noise_samples", s.noise_samples},
                        {"fused_observations", s.fuse && s.noise.any()},
                        {"candidates", s.candidates},
                        {"feasible", feasible()},
                        {"simulated", simulated()},
                        {"simulations_given_up", simulations_given_up()},
                        {"methods", nlohmann::json::array()},
                        {"rows", std::move(rows)}};
  for (const MethodStats* m : {&model_stats(), &physics_stats(), &heuristic_stats()}) {
    if (m->tasks) doc["methods"].push_back(m->json());
  }
  return doc;
}

const char* ClosedLoopEvaluation::cone() const {
  return impl_->config.physics.elliptic_cones ? "elliptic" : "pyramidal";
}

}  // namespace pushgn::cli
