// pushgn-bench-crowded: the cost of a push in crowded scenes, complete graphs against the edge
// rule (docs/model.md, "Interaction graph"; issue 42): prediction of a planner's batch and one
// planned push per object count, the two models (the same weights) timed in alternation in this
// one process, with the edges per push and the batch's memory.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "kernel_peak.hpp"  // thread_cpu_seconds
#include "memory_plan.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/model.hpp"
#include "pushgn/planner.hpp"
#include "pushgn/relations.hpp"

namespace pushgn::bench {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Settings {
  std::vector<int> objects{5, 10, 20, 40, 64};
  int batch = 200;           // pushes per predict call (the planner's candidates per expansion)
  double edge_radius = 0.2;  // m
  int threads = 1;
  int runs = 5;  // timed runs per model and case (the best is reported), after one warm-up
  bool plan = true, cpu_clock = false, estimate_only = false;
  std::int64_t memory_limit = 0;
  std::string json_path;
  std::uint64_t seed = 1;
};

int usage(int code) {
  std::fprintf(code ? stderr : stdout,
               "usage: pushgn-bench-crowded [--objects 5,10,20,40,64] [--batch 200] [--edge-radius 0.2]\n"
               "                            [--threads 1] [--runs 5] [--no-plan] [--cpu-clock]\n"
               "                            [--memory-limit 2G] [--estimate] [--json FILE] [--seed N]\n"
               "The cost of a push as scenes fill up: for each object count, one scene of boxes at the\n"
               "density of a table top (a square of side 0.25 m x sqrt(N)), a batch of candidate pushes\n"
               "predicted by the paper model (random weights) with complete graphs and with the edge\n"
               "rule of radius R (the same weights), and one push planned with each (Planner::plan,\n"
               "max_pushes 1, default candidates; a goal: box0 right of box1, or left of it where it is\n"
               "already right of it; the others stay put).\n"
               "The two models are timed in alternation, the best of --runs each; the edges per push\n"
               "and the graph batch's bytes are printed beside. A case whose complete batch would not\n"
               "fit in MemAvailable (or --memory-limit) is skipped with a line saying so; --estimate\n"
               "prints the estimates and exits. --cpu-clock times by the calling thread's CPU time\n"
               "(use with --threads 1 on a shared machine). Untrained weights: the timings are those\n"
               "of a trained model of the same architecture; the predictions mean nothing.\n");
  return code;
}

std::vector<int> parse_list(const char* text) {
  std::vector<int> out;
  for (const char* p = text; *p;) {
    char* end = nullptr;
    const long v = std::strtol(p, &end, 10);
    if (end == p || v < 1 || v > kMaxObjects) return {};
    out.push_back(static_cast<int>(v));
    p = *end == ',' ? end + 1 : end;
    if (*end && *end != ',') return {};
  }
  return out;
}

bool parse(int argc, char** argv, Settings& s) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") std::exit(usage(0));
    if (a == "--no-plan") {
      s.plan = false;
    } else if (a == "--cpu-clock") {
      s.cpu_clock = true;
    } else if (a == "--estimate") {
      s.estimate_only = true;
    } else if (a == "--objects" && has_value) {
      s.objects = parse_list(argv[++i]);
      if (s.objects.empty()) return false;
    } else if (a == "--batch" && has_value) {
      s.batch = std::atoi(argv[++i]);
      if (s.batch < 1 || s.batch > 100000) return false;
    } else if (a == "--edge-radius" && has_value) {
      s.edge_radius = std::atof(argv[++i]);
      if (!(s.edge_radius > 0 && s.edge_radius <= kMaxEdgeRadiusMm / 1000.0)) return false;
    } else if (a == "--threads" && has_value) {
      s.threads = std::atoi(argv[++i]);
      if (s.threads < 1 || s.threads > 1024) return false;
    } else if (a == "--runs" && has_value) {
      s.runs = std::atoi(argv[++i]);
      if (s.runs < 1 || s.runs > 1000) return false;
    } else if (a == "--memory-limit" && has_value) {
      s.memory_limit = parse_bytes(argv[++i]);
    } else if (a == "--json" && has_value) {
      s.json_path = argv[++i];
    } else if (a == "--seed" && has_value) {
      s.seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "pushgn-bench-crowded: unknown or incomplete option '%s'\n", a.c_str());
      return false;
    }
  }
  return true;
}

// The best of `runs` timed calls of each function, alternating a, b, a, b... after a warm-up each.
std::pair<double, double> best_of_alternating(const std::function<void()>& a, const std::function<void()>& b,
                                              const Settings& s) {
  const auto time = [&](const std::function<void()>& f) {
    const auto t0 = Clock::now();
    const double c0 = s.cpu_clock ? thread_cpu_seconds() : 0.0;
    f();
    return s.cpu_clock ? thread_cpu_seconds() - c0 : std::chrono::duration<double>(Clock::now() - t0).count();
  };
  time(a);
  time(b);
  double ba = std::numeric_limits<double>::infinity(), bb = ba;
  for (int r = 0; r < s.runs; ++r) {
    ba = std::min(ba, time(a));
    bb = std::min(bb, time(b));
  }
  return {ba, bb};
}

int run(const Settings& s) {
  const MemoryLimit memory = MemoryLimit::of(s.memory_limit);
  Architecture arch = Architecture::paper();
  const ModelParams complete_params = ModelParams::random(arch, s.seed);
  ModelParams rule_params = complete_params;
  rule_params.arch.edge_radius_mm = edge_radius_mm(s.edge_radius, "--edge-radius");
  PredictorOptions options;
  options.threads = s.threads;
  options.max_objects = kMaxObjects;
  const Model complete_model(complete_params), rule_model(rule_params);
  Predictor complete(complete_model, options), rule(rule_model, options);
  std::printf(
      "pushgn-bench-crowded: paper architecture, random weights; batch %d; edge rule r = %.3f m; %d thread%s; "
      "%s\n",
      s.batch, s.edge_radius, s.threads, s.threads == 1 ? "" : "s", s.cpu_clock ? "thread CPU time" : "wall clock");
  std::printf("%7s %12s %12s %10s %12s %12s %8s %11s %11s %8s\n", "objects", "edges/push", "(complete)", "MiB/batch",
              "predict ms", "(complete)", "ratio", "plan ms", "(complete)", "ratio");
  json rows = json::array(), skipped = json::array();
  for (int n : s.objects) {
    std::mt19937_64 rng(s.seed + static_cast<std::uint64_t>(n));
    const Scene scene = random_scene(n, rng);
    const std::vector<Push> pushes = random_pushes(scene, s.batch, rng);
    // The complete batch bounds both (the rule's edges are a subset), with the Predictor's buffers.
    const BatchShape shape = BatchShape::complete(n, s.batch);
    const std::int64_t need = graph_batch_bytes(shape) + pushgn_bytes(arch, shape, s.threads);
    const std::int64_t room = memory.room();
    if (s.estimate_only) {
      std::printf("%7d estimated %s per predict call; room %s (%s)\n", n, format_bytes(double(need)).c_str(),
                  format_bytes(double(room)).c_str(), memory.source());
      continue;
    }
    if (2 * need > room) {  // both models' workspaces live at once
      std::printf("%7d skipped: the two predictors need about %s, %s free (%s)\n", n,
                  format_bytes(2.0 * double(need)).c_str(), format_bytes(double(room)).c_str(), memory.source());
      skipped.push_back({{"objects", n}, {"estimated_bytes", 2 * need}, {"room_bytes", room}});
      continue;
    }
    const GraphBatch sparse = build_push_graphs(scene, pushes, BoxFrames::given, {}, s.edge_radius);
    const double edges_rule = double(sparse.total_edges()) / s.batch, edges_complete = double(n) * (n - 1);
    const double batch_mib = double(batch_bytes(sparse.total_nodes(), sparse.total_edges())) / double(1 << 20);
    std::vector<Scene> out_c, out_r;
    const auto [t_rule, t_complete] = best_of_alternating([&] { rule.predict(scene, pushes, out_r); },
                                                          [&] { complete.predict(scene, pushes, out_c); }, s);
    double p_rule = NAN, p_complete = NAN;
    if (s.plan) {
      // A goal that does not hold yet (else the planner returns at once): box0 right of box1, or
      // left of it where it is already right of it.
      Goal goal;
      goal.relations.push_back({RelationKind::right_of, 0, n > 1 ? 1 : 0});
      if (n > 1 && evaluate_relation(scene, goal.relations[0], goal.frame, goal.thresholds).holds)
        goal.relations[0].kind = RelationKind::left_of;
      PlanOptions plan_options;
      plan_options.max_pushes = 1;
      Planner rule_planner(rule_model, {}, options), complete_planner(complete_model, {}, options);
      if (n > 1) {
        std::tie(p_rule, p_complete) =
            best_of_alternating([&] { (void)rule_planner.plan(scene, goal, plan_options); },
                                [&] { (void)complete_planner.plan(scene, goal, plan_options); }, s);
      }
    }
    std::printf("%7d %12.1f %12.0f %10.2f %12.2f %12.2f %8.2f %11.1f %11.1f %8.2f\n", n, edges_rule, edges_complete,
                batch_mib, t_rule * 1e3, t_complete * 1e3, t_complete / t_rule, p_rule * 1e3, p_complete * 1e3,
                p_complete / p_rule);
    rows.push_back({{"objects", n},
                    {"batch", s.batch},
                    {"edges_per_push_rule", edges_rule},
                    {"edges_per_push_complete", edges_complete},
                    {"batch_bytes_rule", batch_bytes(sparse.total_nodes(), sparse.total_edges())},
                    {"predict_ms_rule", t_rule * 1e3},
                    {"predict_ms_complete", t_complete * 1e3},
                    {"plan_ms_rule", std::isnan(p_rule) ? json(nullptr) : json(p_rule * 1e3)},
                    {"plan_ms_complete", std::isnan(p_complete) ? json(nullptr) : json(p_complete * 1e3)}});
  }
  if (!s.json_path.empty() && !s.estimate_only) {
    const json doc = {{"benchmark", "pushgn-bench-crowded"},
                      {"clock", s.cpu_clock ? "thread-cpu" : "wall"},
                      {"threads", s.threads},
                      {"edge_radius_m", s.edge_radius},
                      {"rows", rows},
                      {"skipped", skipped},
                      {"peak_rss_bytes", peak_rss()}};
    std::ofstream f(s.json_path);
    f << doc.dump(2) << "\n";
    if (!f) throw Error(s.json_path + ": cannot write");
  }
  std::fprintf(stderr, "pushgn-bench-crowded: peak resident set %s\n", format_bytes(double(peak_rss())).c_str());
  return 0;
}

}  // namespace
}  // namespace pushgn::bench

int main(int argc, char** argv) {
  pushgn::bench::Settings s;
  if (!pushgn::bench::parse(argc, argv, s)) return pushgn::bench::usage(2);
  try {
    return pushgn::bench::run(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn-bench-crowded: %s\n", e.what());
    return 1;
  }
}
