// pushgn plan: the pushes that make a goal of spatial relations true, explained.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "args.hpp"
#include "commands.hpp"
#include "cone_option.hpp"
#include "planner/mujoco_outcome.hpp"
#include "planner/plan_picture.hpp"
#include "planner/training_physics.hpp"
#include "pose_noise_option.hpp"
#include "precision_option.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/planner.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kPlanUsage =
    "usage: pushgn plan (--weights W.pgnw | --physics) --scene S.json --goal \"right_of(a, b)\" [--goal ...]\n"
    "                   [--candidates 200] [--max-pushes 3] [--refine-rounds 2] [--extra-rounds 4] [--seed 1]\n"
    "                   [--no-stay-put] [--pose-noise M,DEG [--noise-samples 4]]\n"
    "                   [--bf16 | --int8] [--mirror-average] [--threads T] [--max-objects 64]\n"
    "                   [--allow-untrained-object-counts]\n"
    "                   [--json OUT.json] [--svg OUT.svg]\n"
    "\n"
    "Plans up to --max-pushes pushes that make every goal relation true (docs/planner.md).\n"
    "  --weights W        model weight file (.pgnw)\n"
    "  --physics          predict with MuJoCo (the data generator's physics) instead: slow ground truth\n"
    "  --cone C           with --physics: friction cones, elliptic (the generator's default) or pyramidal\n"
    "  --scene S          scene file; may also give \"frame\", \"reachable\" and \"obstacles\"\n"
    "  --goal G           right_of, left_of, behind, in_front_of, near, apart (subject, reference),\n"
    "                     objects by name or index; several --goal or \"and\" make a conjunction\n"
    "  --candidates N     candidate pushes per model batch (default 200)\n"
    "  --max-pushes K     longest plan, 1..5 (default 3)\n"
    "  --refine-rounds R  cross-entropy rounds per expansion (default 2)\n"
    "  --extra-rounds X   up to X more rounds while no candidate robustly reaches the goal (default 4)\n"
    "  --seed S           random seed (default 1); same inputs and seed give the same plan\n"
    "  --no-stay-put      let objects that are no subject move\n"
    "  --pose-noise M,DEG the scene's poses are observed with this error, one standard deviation per\n"
    "                     box (M metres on x and on y, DEG degrees about the vertical): pushes must\n"
    "                     succeed from --noise-samples noisy copies of the scene too (default 4;\n"
    "                     1 + N times the model work; docs/planner.md, \"Pose noise\")\n"
    "  --noise-samples N  noisy copies per candidate, 0..64 (0: plan on the scene as given)\n"
    "  --bf16             run the model's process block in bf16 (fast with AVX512_BF16; docs/performance.md)\n"
    "  --int8             run it in int8 (fast with AVX512_VNNI)\n"
    "  --mirror-average   predict every candidate and its mirror image, averaged (more accurate\n"
    "                     predictions, twice the model time; docs/accuracy.md)\n"
    "  --threads T        model threads (default 0: all cores); plans are the same for any T\n"
    "  --max-objects N    largest scene the model accepts, 1..256 (default 64; the work grows as N^2)\n"
    "  --allow-untrained-object-counts  plan on a scene whose object count lies outside the counts the\n"
    "                     model was trained on (pushgn info; default: an error; docs/model.md)\n"
    "  --json OUT         write the plan as JSON (\"-\": standard output)\n"
    "  --svg OUT          draw the plan top-down\n"
    "  --repeat N         plan N times and print the fastest and median time (timing)\n"
    "Exit status 0 also when no plan reaches the goal: read \"satisfied\".\n";

namespace {

// Takes every --goal out of argv (Args keeps one value per option).
std::vector<std::string> take_goals(std::vector<std::string>& argv) {
  std::vector<std::string> goals, rest;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (argv[i] == "--goal") {
      if (i + 1 >= argv.size()) throw UsageError{"option --goal needs a value"};
      goals.push_back(argv[++i]);
    } else if (argv[i].rfind("--goal=", 0) == 0) {
      goals.push_back(argv[i].substr(7));
    } else {
      rest.push_back(argv[i]);
    }
  }
  argv = std::move(rest);
  return goals;
}

int bounded(const Args& args, const std::string& name, long long fallback, long long lo, long long hi) {
  const long long v = args.integer(name, fallback);
  if (v < lo || v > hi) throw UsageError{"--" + name + " must be in " + std::to_string(lo) + ".." + std::to_string(hi)};
  return static_cast<int>(v);
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error(path + ": cannot write");
}

std::string label(const Scene& s, int i) { return object_label(s, static_cast<std::size_t>(i)); }

void print_plan(const Plan& plan, const PlanningScene& ps, const Goal& goal, const PlannerSetup& setup) {
  std::printf("goal: %s%s\n", goal_to_string(goal, ps.scene).c_str(), goal.stay_put ? " (others stay put)" : "");
  std::printf("plan: %zu push%s, goal %s\n", plan.pushes.size(), plan.pushes.size() == 1 ? "" : "es",
              plan.satisfied ? "reached (predicted)" : "NOT reached");
  for (std::size_t k = 0; k < plan.pushes.size(); ++k) {
    const PlannedPush& p = plan.pushes[k];
    const Trajectory& t = p.trajectory;
    std::printf(
        "  push %zu: %-12s direction (%.3f, %.3f)  endpoint (%.3f, %.3f, %.3f)  from (%.3f, %.3f)  %.1f cm  arm %s, "
        "hand yaw %+.0f deg\n",
        k + 1, label(ps.scene, p.target).c_str(), p.push.direction[0], p.push.direction[1], p.push.endpoint[0],
        p.push.endpoint[1], p.push.endpoint[2], p.start[0], p.start[1], 100 * p.length,
        t.arm >= 0 ? setup.arms[t.arm].name.c_str() : "none", t.hand_yaw * 180 / M_PI);
  }
  std::printf("relations after the plan:\n");
  for (std::size_t i = 0; i < goal.relations.size(); ++i) {
    const RelationResult& r = plan.result.relations[i];
    const bool deg = is_directional(goal.relations[i].kind);
    std::printf("  %-40s %-5s margin %7.2f %s  gap %6.1f cm\n", relation_to_string(goal.relations[i], ps.scene).c_str(),
                r.holds ? "holds" : "fails", deg ? r.margin : 100 * r.margin, deg ? "deg" : "cm ", 100 * r.gap);
  }
  if (!plan.result.stay_put.empty()) std::printf("stay put:\n");
  for (const StayPutResult& s : plan.result.stay_put) {
    std::printf("  %-16s moved %5.1f cm  turned %5.1f deg  %s\n", label(ps.scene, s.object).c_str(), 100 * s.moved,
                s.turned_deg, s.ok ? "ok" : "DISTURBED");
  }
  const FilterCounts& f = plan.filtered;
  std::printf(
      "candidates: %lld sampled; removed: %lld outside reach, %lld start collision, %lld no contact, %lld other object "
      "first, "
      "%lld obstacle in path; %lld predicted, %lld then into an obstacle\n",
      f.sampled, f.outside_reach, f.start_collision, f.no_contact, f.other_object_first, f.obstacle_in_path,
      f.predicted, f.predicted_into_obstacle);
  std::printf("time: %.1f ms (pre-filters %.2f, model %.1f, scoring %.2f) in %d model batches\n", plan.time_ms.total,
              plan.time_ms.prefilter, plan.time_ms.predict, plan.time_ms.scoring, plan.expansions);
}

}  // namespace

int run_plan(const std::vector<std::string>& argv_in) {
  std::vector<std::string> argv = argv_in;
  const std::vector<std::string> goals = take_goals(argv);
  const Args args(argv, {{"weights", true},
                         {"physics", false},
                         {"cone", true},
                         {"scene", true},
                         {"candidates", true},
                         {"max-pushes", true},
                         {"refine-rounds", true},
                         {"extra-rounds", true},
                         {"seed", true},
                         {"no-stay-put", false},
                         {"bf16", false},
                         {"int8", false},
                         {"mirror-average", false},
                         {"threads", true},
                         {"max-objects", true},
                         {"allow-untrained-object-counts", false},
                         {"json", true},
                         {"svg", true},
                         {"repeat", true},
                         {"pose-noise", true},
                         {"noise-samples", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  if (goals.empty()) throw UsageError{"missing required option --goal"};
  PlanOptions options;
  options.candidates = bounded(args, "candidates", options.candidates, 1, 100000);
  options.max_pushes = bounded(args, "max-pushes", options.max_pushes, 1, 5);
  options.refine_rounds = bounded(args, "refine-rounds", options.refine_rounds, 0, 20);
  options.extra_rounds = bounded(args, "extra-rounds", options.extra_rounds, 0, 20);
  const long long seed = args.integer("seed", 1);
  if (seed < 0) throw UsageError{"--seed must be >= 0"};
  options.seed = static_cast<std::uint64_t>(seed);
  if (args.has("noise-samples") && !args.has("pose-noise")) throw UsageError{"--noise-samples needs --pose-noise"};
  if (args.has("pose-noise")) {
    const PoseNoise noise = parse_pose_noise(args.get("pose-noise", ""));
    options.pose_noise_m = noise.position_m;
    options.pose_noise_deg = noise.yaw_deg;
    options.noise_samples = parse_noise_samples(args, kFrontEndNoiseSamples);
  }
  if (args.has("physics") == args.has("weights")) throw UsageError{"give either --weights or --physics"};
  if (args.has("cone") && !args.has("physics")) throw UsageError{"--cone sets the physics of --physics"};
  if (args.has("physics") && (args.has("bf16") || args.has("int8") || args.has("threads") ||
                              args.has("mirror-average") || args.has("allow-untrained-object-counts")))
    throw UsageError{
        "--bf16, --int8, --mirror-average, --threads and --allow-untrained-object-counts choose how the model runs; "
        "--physics has no model"};
  PredictorOptions run;
  run.threads = bounded(args, "threads", 0, 0, 1024);
  run.max_objects = bounded(args, "max-objects", run.max_objects, 1, kMaxObjects);
  run.precision = parse_precision_flags(args);
  run.mirror_average = args.has("mirror-average");
  run.allow_untrained_object_counts = args.has("allow-untrained-object-counts");

  const PlanningScene ps = load_planning_scene(args.required("scene"));
  Goal goal;
  for (const std::string& g : goals) {
    for (const Relation& r : parse_relations(g, ps.scene)) goal.relations.push_back(r);
  }
  goal.frame = ps.frame;
  goal.stay_put = !args.has("no-stay-put");
  PlannerSetup setup;
  setup.obstacles = ps.obstacles;
  if (ps.reachable) setup.reachable = *ps.reachable;
  datagen::GeneratorConfig physics;  // the generator's defaults
  if (args.has("cone")) physics.physics.elliptic_cones = parse_cone_option(args.get("cone", ""));
  std::unique_ptr<MujocoOutcomeModel> mujoco;
  std::unique_ptr<PredictorOutcomeModel> learned;
  std::unique_ptr<Planner> owned;
  if (args.has("physics")) {
    const datagen::ScenePhysics p = fixed_physics(physics);
    setup.pusher = p.pusher;
    mujoco = std::make_unique<MujocoOutcomeModel>(p, physics.settle, physics.shortcuts);
    owned = std::make_unique<Planner>(*mujoco, setup);
  } else {
    learned = std::make_unique<PredictorOutcomeModel>(Model::load(args.get("weights", "")), run);
    owned = std::make_unique<Planner>(*learned, setup);
  }
  Planner& planner = *owned;
  const Plan plan = planner.plan(ps.scene, goal, options);
  const int repeat = bounded(args, "repeat", 1, 1, 100000);
  std::vector<PlanTiming> times = {plan.time_ms};
  for (int i = 1; i < repeat; ++i) times.push_back(planner.plan(ps.scene, goal, options).time_ms);

  const std::string json_out = args.get("json", "");
  if (json_out == "-") {
    std::printf("%s\n", plan_to_json(plan, ps.scene, goal, planner.setup()).c_str());
  } else {
    print_plan(plan, ps, goal, planner.setup());
    if (!json_out.empty()) write_file(json_out, plan_to_json(plan, ps.scene, goal, planner.setup()) + "\n");
  }
  if (args.has("svg")) write_file(args.get("svg", ""), plan_svg(ps, goal, plan, planner.setup()));
  if (repeat > 1) {
    // Same seed every time: the same work, so the spread is the machine's.
    std::sort(times.begin(), times.end(), [](const PlanTiming& a, const PlanTiming& b) { return a.total < b.total; });
    const PlanTiming& fastest = times.front();
    const PlanTiming& median = times[times.size() / 2];
    std::fprintf(
        json_out == "-" ? stderr : stdout,
        "time over %d plans: fastest %.2f ms (pre-filters %.2f, model %.2f), median %.2f ms (pre-filters %.2f, "
        "model %.2f)\n",
        repeat, fastest.total, fastest.prefilter, fastest.predict, median.total, median.prefilter, median.predict);
  }
  return 0;
}

}  // namespace pushgn::cli
