// Closed-loop evaluation of the planner in MuJoCo (docs/planner.md, "Evaluation"): random scenes
// and relation goals of a task family; MuJoCo's own planner decides which tasks are feasible; the
// model's plans are executed in MuJoCo (closed loop: the first push, observe, replan) and judged on
// the true poses; optional baselines (the MuJoCo-driven planner, a straight-push heuristic).
// `pushgn evalplan` is its command line; benchmarks and other front ends use it the same way.
//
//   ClosedLoopEvaluation eval(Model::load("w.pgnw"), settings);
//   for (long long t = 0; t < 100; ++t) reports.push_back(eval.run(t));
//   double rate = eval.model_stats().success_rate_feasible();
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "planner/eval_tasks.hpp"
#include "pushgn/planner.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

// What one method did on one task.
struct TaskOutcome {
  bool predicted = false, success = false;
  int pushes = 0;
  int fixture_hits = 0;  // executed pushes whose pusher met a static fixture
  double plan_ms = 0;
  double predicted_margin = 0;  // smallest normalised relation margin the first plan predicted
  std::string failed;           // "relation", "stay_put", "fixture", "simulation" (MuJoCo gave up) or "" (what broke)
};

// One method's totals over the tasks run.
struct MethodStats {
  std::string name;
  int tasks = 0, feasible = 0, success = 0, success_feasible = 0, predicted = 0, false_positive = 0;
  long long pushes = 0, fixture_hits = 0;
  std::vector<double> plan_ms;

  // Counts one task's outcome.
  void add(const TaskOutcome& o, bool feasible_task);
  // The totals as evalplan's JSON "methods" entry.
  nlohmann::json json() const;
};

// Wilson score interval of k successes in n trials at 95 %.
std::pair<double, double> wilson95(int k, int n);
// The median (upper of the two middle values) and the mean; 0 for none.
double median(std::vector<double> v);
double mean(const std::vector<double>& v);

// The settings of an evaluation: evalplan's options.
struct EvalPlanSettings {
  TaskFamily family = TaskFamily::basic;
  std::uint64_t seed = 0;
  int max_pushes = 1;    // 1..5
  int candidates = 200;  // per batch, for every planner
  bool closed_loop = true;
  bool physics = false, heuristic = false;  // also run the baselines
  PoseNoise noise;                          // of every observation (evalplan: 5 mm, 2 deg for the noisy family)
  int noise_samples = 0;                    // the model's planner is told the noise through noisy copies
  bool fuse = true;                         // fuse observations (pushgn::ObservationFilter)
  PredictorOptions run;
  std::optional<bool> elliptic_cones;  // simulation cones; default: those of the model's training data
};

// One task and what every method run did on it.
struct TaskReport {
  long long task = 0;
  std::size_t objects = 0, fixtures = 0;
  std::size_t cylinders = 0, lying = 0;  // of the objects: cylinders, and those of them lying on their side
  std::string goal;
  bool feasible = false;
  std::size_t oracle_pushes = 0;
  TaskOutcome model;
  std::optional<TaskOutcome> physics, heuristic;
  long long simulated = 0, simulations_given_up = 0;  // MuJoCo's pushes for this task (not in json())

  // The task as an entry of evalplan's JSON "rows".
  nlohmann::json json() const;
  // Every field, as one rank of an MPI job sends the report to rank 0 (docs/cluster.md), and back.
  std::string serialize() const;
  // Throws Error on text that serialize() did not write.
  static TaskReport deserialize(const std::string& text);
};

class ClosedLoopEvaluation {
 public:
  // Throws Error for settings out of range or when the model cannot plan them.
  ClosedLoopEvaluation(Model model, const EvalPlanSettings& settings);
  ~ClosedLoopEvaluation();
  ClosedLoopEvaluation(const ClosedLoopEvaluation&) = delete;
  ClosedLoopEvaluation& operator=(const ClosedLoopEvaluation&) = delete;

  // Runs task `t` (a function of the seed and t alone); writes the planners' steps to `trace`
  // when given.
  TaskReport run(long long t, std::FILE* trace = nullptr);
  // Counts a task run elsewhere (by another rank of an MPI job) as run() counts its own.
  void add(const TaskReport& report);

  const EvalPlanSettings& settings() const;
  const MethodStats& model_stats() const;
  const MethodStats& physics_stats() const;
  const MethodStats& heuristic_stats() const;
  int feasible() const;                    // tasks run that MuJoCo's planner solved
  long long simulated() const;             // pushes MuJoCo simulated for feasibility and the physics planner
  long long simulations_given_up() const;  // of those, given up by MuJoCo (counted as moving nothing)
  const char* cone() const;                // "elliptic" or "pyramidal"

  // evalplan's JSON document (docs/planner.md) for the tasks [first, first + tasks) run so far,
  // with their `rows` (TaskReport::json of each, in order).
  nlohmann::json json(long long first, long long tasks, nlohmann::json rows) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgn::cli
