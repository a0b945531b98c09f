// pushgn evalplan: closed-loop evaluation of the planner in MuJoCo (docs/planner.md, "Evaluation").
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "cone_option.hpp"
#include "mpi_world.hpp"
#include "planner/closed_loop_eval.hpp"
#include "pose_noise_option.hpp"
#include "precision_option.hpp"
#include "pushgn/planner.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kEvalplanUsage =
    "usage: pushgn evalplan --weights W.pgnw --tasks N --seed S [--max-pushes K] [--candidates 200]\n"
    "                       [--physics] [--heuristic] [--open-loop] [--first T] [--cone C] [--json OUT.json]\n"
    "                       [--family F] [--pose-noise M,DEG] [--noise-samples M] [--no-fusion] [--bf16 | --int8]\n"
    "                       [--mirror-average] [--allow-untrained-object-counts] [--threads T] [--quiet]\n"
    "                       [--trace]\n"
    "\n"
    "Random scenes of the generator's distribution and random relation goals that do not hold\n"
    "yet (docs/planner.md, \"Evaluation\"). A task is feasible when the planner driven by MuJoCo, sampling without\n"
    "refinement, finds pushes whose simulated outcome reaches the goal. The model's plan is\n"
    "executed in MuJoCo; success = goal and stay-put hold in the simulated result.\n"
    "  --weights W     model weight file (.pgnw)\n"
    "  --tasks N       number of tasks; --first T: start at task T (default 0)\n"
    "  --seed S        task seed\n"
    "  --max-pushes K  longest plan, 1..5 (default 1)\n"
    "  --candidates C  candidates per batch, for every planner (default 200)\n"
    "  --physics       also run the planner driven by MuJoCo instead of the model (slow baseline)\n"
    "  --heuristic     also run the no-model floor: push the subject straight towards the goal\n"
    "  --cone C        friction cones of the simulation, pyramidal or elliptic (default: those of the\n"
    "                  model's training data, recorded in its metadata; elliptic for an untrained one)\n"
    "  --open-loop     execute each whole plan blindly (default: execute its first push, observe\n"
    "                  the simulated scene, replan with the pushes left)\n"
    "  --family F      basic (2-5 boxes, one relation; default), clutter (6-10 boxes, one relation),\n"
    "                  compound (3-5 boxes, two relations sharing their subject; use --max-pushes 3),\n"
    "                  noisy (basic and clutter tasks alternating; --pose-noise 0.005,2 unless given),\n"
    "                  obstacles (2-5 boxes among 1-3 static fixtures the pusher must not touch),\n"
    "                  shapes (2-6 boxes and cylinders, standing and lying, at least one cylinder;\n"
    "                  needs a model with shape inputs),\n"
    "                  crowded (15-30 boxes, one relation: beyond the 1-10 objects the general\n"
    "                  models were trained on; needs --allow-untrained-object-counts for them)\n"
    "  --pose-noise M,DEG  perturb every observed box at every (re)planning step: Gaussian, M metres\n"
    "                  in x and y, DEG degrees about the vertical; execution uses the true poses\n"
    "  --noise-samples M  tell the model's planner the pose noise: it also predicts every candidate\n"
    "                  from M noisy copies of the observed scene and keeps the worst (default 0)\n"
    "  --no-fusion     plan on each noisy observation as it is (default: the planners' loop fuses a\n"
    "                  box's observations while they agree and no push was predicted to move it,\n"
    "                  pushgn::ObservationFilter; the heuristic never does)\n"
    "  --bf16, --int8  run the model's process block in bf16, or most of the model in int8\n"
    "                  (default fp32; docs/performance.md)\n"
    "  --mirror-average  the model predicts every candidate and its mirror image, averaged\n"
    "  --allow-untrained-object-counts  let the model plan tasks whose object count lies outside the\n"
    "                  counts it was trained on (pushgn info; default: an error; docs/model.md)\n"
    "  --threads T     the model's predictor threads (default 0: all cores)\n"
    "  --json OUT      write the figures and every task as JSON\n"
    "  --quiet         no line per task\n"
    "  --trace         write every (re)planning step of the planners' loops to stderr: the goal as\n"
    "                  the planner sees it and as it truly is, and what the plan decided\n"
    "Under MPI (mpirun -np N pushgn evalplan ...) rank k runs tasks k, k + N, ... and rank 0 prints\n"
    "every task's line and the summary and writes --json: the same per-task outcomes as one process\n"
    "(docs/cluster.md).\n";

int run_evalplan(const std::vector<std::string>& argv) {
  const Args args(argv, {{"weights", true},    {"tasks", true},         {"seed", true},
                         {"first", true},      {"max-pushes", true},    {"candidates", true},
                         {"physics", false},   {"heuristic", false},    {"json", true},
                         {"quiet", false},     {"open-loop", false},    {"family", true},
                         {"pose-noise", true}, {"noise-samples", true}, {"no-fusion", false},
                         {"bf16", false},      {"int8", false},         {"mirror-average", false},
                         {"trace", false},     {"cone", true},          {"allow-untrained-object-counts", false},
                         {"threads", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const long long tasks = args.integer("tasks", -1), seed = args.integer("seed", -1), first = args.integer("first", 0);
  if (tasks < 1) throw UsageError{"--tasks must be >= 1"};
  if (seed < 0) throw UsageError{"--seed must be given and >= 0"};
  if (first < 0) throw UsageError{"--first must be >= 0"};
  const long long max_pushes = args.integer("max-pushes", 1), candidates = args.integer("candidates", 200);
  if (max_pushes < 1 || max_pushes > 5) throw UsageError{"--max-pushes must be in 1..5"};
  if (candidates < 1 || candidates > 100000) throw UsageError{"--candidates must be in 1..100000"};
  const bool quiet = args.has("quiet"), closed_loop = !args.has("open-loop");
  std::FILE* const trace = args.has("trace") ? stderr : nullptr;
  TaskFamily family = TaskFamily::basic;
  try {
    family = parse_task_family(args.get("family", "basic"));
  } catch (const Error& e) {
    throw UsageError{std::string("--family: ") + e.what()};
  }
  PoseNoise noise;
  if (family == TaskFamily::noisy) noise = kNoisyFamilyNoise;
  if (args.has("pose-noise")) noise = parse_pose_noise(args.get("pose-noise", ""));

  EvalPlanSettings settings;
  settings.family = family;
  settings.seed = static_cast<std::uint64_t>(seed);
  settings.max_pushes = static_cast<int>(max_pushes);
  settings.candidates = static_cast<int>(candidates);
  settings.closed_loop = closed_loop;
  settings.physics = args.has("physics");
  settings.heuristic = args.has("heuristic");
  settings.noise = noise;
  settings.noise_samples = parse_noise_samples(args, 0);
  settings.fuse = !args.has("no-fusion");
  if (settings.noise_samples > 0 && !noise.any())
    throw UsageError{"--noise-samples needs pose noise (--pose-noise or --family noisy)"};
  if (args.has("cone")) settings.elliptic_cones = parse_cone_option(args.get("cone", ""));
  settings.run.precision = parse_precision_flags(args);
  settings.run.mirror_average = args.has("mirror-average");
  settings.run.allow_untrained_object_counts = args.has("allow-untrained-object-counts");
  const long long threads = args.integer("threads", 0);
  if (threads < 0 || threads > 1024) throw UsageError{"--threads expects 0 (all cores) to 1024"};
  settings.run.threads = static_cast<int>(threads);
  const int noise_samples = settings.noise_samples;
  const bool fuse = settings.fuse;
  const PredictorOptions& run = settings.run;
  const char* precision = precision_name(run.precision);
  ClosedLoopEvaluation eval(Model::load(args.required("weights")), settings);
  const char* cone = eval.cone();

  // Under MPI rank k runs the tasks k, k + N, ... of the range and sends each report to rank 0,
  // which prints and counts every task in order (docs/cluster.md, "Evaluation").
  const MpiWorld world = mpi_world();
  nlohmann::json rows = nlohmann::json::array();
  for (long long t = first; t < first + tasks; ++t) {
    const int owner = static_cast<int>((t - first) % world.size);
    TaskReport r;
    if (owner == world.rank) {
      r = eval.run(t, trace);
      if (world.rank != 0) mpi_send_text(0, r.serialize());
    } else if (world.rank == 0) {
      r = TaskReport::deserialize(mpi_receive_text(owner));
      if (r.task != t) throw Error("evalplan: rank " + std::to_string(owner) + " sent task " + std::to_string(r.task));
      eval.add(r);
    }
    if (world.rank != 0) continue;
    const std::string objects = r.cylinders == 0 ? std::to_string(r.objects) + " boxes, "
                                                 : std::to_string(r.objects - r.cylinders) + " boxes and " +
                                                       std::to_string(r.cylinders) + " cylinders (" +
                                                       std::to_string(r.lying) + " lying), ";
    std::string line = "task " + std::to_string(t) + ": " + objects +
                       (r.fixtures ? std::to_string(r.fixtures) + " fixtures, " : std::string()) + r.goal +
                       ", feasible " + (r.feasible ? "yes" : "no") + "; model: predicted " +
                       (r.model.predicted ? "yes" : "no") + ", MuJoCo " + (r.model.success ? "yes" : "no") +
                       (r.model.fixture_hits ? " (the pusher met a fixture)" : "");
    if (r.physics) line += std::string("; physics: ") + (r.physics->success ? "yes" : "no");
    if (r.heuristic) {
      line += std::string("; heuristic: ") + (r.heuristic->success ? "yes" : "no") +
              (r.heuristic->fixture_hits ? " (met a fixture)" : "");
    }
    rows.push_back(r.json());
    if (!quiet) std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  if (world.rank != 0) return 0;  // rank 0 prints the summary and writes the document
  const int feasible_tasks = eval.feasible();
  const long long simulated = eval.simulated(), simulation_failures = eval.simulations_given_up();
  const MethodStats &model = eval.model_stats(), &physics = eval.physics_stats(), &floor = eval.heuristic_stats();

  std::printf(
      "\n%lld %s tasks (seed %lld, max %lld push%s, %lld candidates, %s, %s cones, pose noise %g m / %g deg%s%s, "
      "model in %s%s), %d feasible (confirmed in MuJoCo); %lld pushes simulated for feasibility and the physics "
      "planner "
      "(%lld given up by MuJoCo, counted as moving nothing)\n",
      tasks, task_family_name(family), seed, max_pushes, max_pushes == 1 ? "" : "es", candidates,
      closed_loop ? "closed loop" : "open loop", cone, noise.position_m, noise.yaw_deg,
      noise_samples > 0 ? (" (model told: " + std::to_string(noise_samples) + " noisy copies)").c_str() : "",
      !noise.any() ? ""
      : fuse       ? ", observations fused"
                   : ", observations not fused",
      precision, run.mirror_average ? ", mirror-averaged" : "", feasible_tasks, simulated, simulation_failures);
  std::printf("%-10s %22s %14s %14s %26s %18s\n", "method", "success among feasible", "95 % interval", "success (all)",
              "predicted success, failed", "plan ms mean/med");
  for (const MethodStats* m : {&model, &physics, &floor}) {
    if (m->tasks == 0) continue;
    const auto [lo, hi] = wilson95(m->success_feasible, m->feasible);
    std::printf("%-10s %14d/%-4d %5.1f%% %6.1f-%5.1f%% %8d/%-4d %14d of %-4d %10.1f/%.1f\n", m->name.c_str(),
                m->success_feasible, m->feasible, m->feasible ? 100.0 * m->success_feasible / m->feasible : 0.0,
                100 * lo, 100 * hi, m->success, m->tasks, m->false_positive, m->predicted, mean(m->plan_ms),
                median(m->plan_ms));
  }
  if (family == TaskFamily::obstacles) {
    std::printf("pushes whose pusher met a fixture in execution:");
    for (const MethodStats* m : {&model, &physics, &floor}) {
      if (m->tasks) std::printf(" %s %lld of %lld;", m->name.c_str(), m->fixture_hits, m->pushes);
    }
    std::printf("\n");
  }
  if (args.has("json")) {
    const nlohmann::json doc = eval.json(first, tasks, std::move(rows));
    std::ofstream out(args.get("json", ""));
    out << doc.dump(2) << "\n";
    if (!out) throw Error(args.get("json", "") + ": cannot write");
  }
  return 0;
}

}  // namespace pushgn::cli
