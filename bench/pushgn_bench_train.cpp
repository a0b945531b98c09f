// pushgn-bench-train: training throughput of the paper model, side by side in one process: the
// native trainer (fp32 on pushgn's kernels) and the LibTorch trainer's module (autograd + Adam) at
// every thread count, with the machine's FMA peak measured in the same rounds. One step = forward
// in training mode, loss, backward, Adam update, on a batch of graphs of random boxes (speed does
// not depend on the values). Prints a table; --json writes the rows. Not a test. Before each
// workload and entrant its memory is estimated (memory_plan.hpp); one that would not fit in
// MemAvailable (or --memory-limit) is skipped with a line saying so; --plan prints the estimates.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "exec/forward_flops.hpp"
#include "kernel_peak.hpp"
#include "memory_plan.hpp"
#include "pushgn/pushgn.hpp"
#include "trainer/native/adam.hpp"
#include "trainer/native/kernel_dense.hpp"
#include "trainer/native/network.hpp"
#include "trainer/push_graphs.hpp"
#include "trainer/trainer.hpp"
#if PUSHGN_BENCH_TORCH
#include "trainer/torch_model.hpp"
#endif

namespace pushgn::bench {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
using train::Normalisation;
using train::PushBatch;

struct Settings {
  int batch = 256;
  int threads = 0;        // native threads; 0: all cores
  double min_time = 1.0;  // seconds of steps per measurement (--full: 2)
  int rounds = 1;         // races; the best of each entrant is reported (--full: 3)
  bool torch = true;
  bool plan = false;              // print the memory estimates and exit
  std::int64_t memory_limit = 0;  // bytes; 0: MemAvailable
  std::string json_path;
};

// Graphs of 8 batches of `batch` pushes of lo..hi boxes (uniform): the largest batch's rows are
// estimated as the mean's, plus 10 % for the draw.
BatchShape workload_shape(int lo, int hi, int batch) {
  double nodes = 0, edges = 0;
  for (int n = lo; n <= hi; ++n) nodes += n, edges += double(n) * (n - 1);
  nodes /= (hi - lo + 1), edges /= (hi - lo + 1);
  return {std::llround(1.1 * nodes * batch), std::llround(1.1 * edges * batch), batch};
}

// The workload's own bytes: PushGraphs (features before and after, indices, pushers) for 8
// batches and the batches copied out of it; the LibTorch entrants also hold them as tensors
// (int64 indices), counted in their need.
std::int64_t workload_bytes(const BatchShape& b) {
  return 8 * 2 * (b.nodes * (2 * kNodeFeatures * 4 + 4) + b.edges * (2 * kEdgeFeatures * 4 + 3 * 4) + b.graphs * 8);
}

// Headroom on the estimates: the measured peaks came within -3 % .. +24 % of them
// (docs/performance.md, "Memory"); their tensors are large enough to be mapped and unmapped
// whole, unlike some of pushgn-bench's.
constexpr double kHeadroom = 1.1;

// Whether `bytes` more fit now; otherwise prints a line saying so and records it in `skipped`.
bool fits(const MemoryLimit& m, std::int64_t bytes, const std::string& objects, const std::string& impl,
          json& skipped) {
  const std::int64_t room = m.room();
  if (kHeadroom * double(bytes) <= double(room)) return true;
  std::fprintf(stderr,
               "pushgn-bench-train: skipped %s at %s objects: needs about %s (with 10 %% headroom), %s free (%s)\n",
               impl.c_str(), objects.c_str(), format_bytes(kHeadroom * double(bytes)).c_str(),
               format_bytes(double(room)).c_str(), m.source());
  skipped.push_back({{"objects", objects},
                     {"impl", impl},
                     {"reason", "memory"},
                     {"estimated_bytes", bytes},
                     {"room_bytes", room < INT64_MAX ? json(room) : json(nullptr)}});
  return false;
}

// A push on a random scene of n upright boxes; the scene after is the scene before jittered.
PushRecord random_push(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double side = 0.25 * std::sqrt(static_cast<double>(n));
  PushRecord r;
  for (int i = 0; i < n; ++i) {
    Object o;
    o.size = {0.05 + 0.15 * unit(rng), 0.05 + 0.15 * unit(rng), 0.05 + 0.15 * unit(rng)};
    o.position = {side * (unit(rng) - 0.5), side * (unit(rng) - 0.5), o.size[2] / 2};
    const double yaw = 6.283185307179586 * unit(rng), c = std::cos(yaw), s = std::sin(yaw);
    o.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
    r.before.objects.push_back(o);
  }
  const double a = 6.283185307179586 * unit(rng);
  const Vec3& c = r.before.objects[0].position;
  r.push = {{std::cos(a), std::sin(a), 0}, {c[0], c[1], 0.065}};
  r.after = r.before;
  for (Object& o : r.after.objects) {
    o.position[0] += 0.02 * (unit(rng) - 0.5);
    o.position[1] += 0.02 * (unit(rng) - 0.5);
  }
  return r;
}

struct Workload {
  std::string objects;  // "1-5" or "6-10"
  std::vector<PushBatch> batches;
  Normalisation norm;
  double graphs = 0, nodes = 0, edges = 0;  // per batch, mean
};

Workload make_workload(int lo, int hi, int batch, int batches, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  train::PushGraphs graphs(BoxFrames::canonical);
  for (int i = 0; i < batch * batches; ++i) graphs.add(random_push(lo + static_cast<int>(rng() % (hi - lo + 1)), rng));
  Workload w;
  w.objects = std::to_string(lo) + "-" + std::to_string(hi);
  w.norm = graphs.normalisation(OutputMode::delta, 1e-3);
  for (int b = 0; b < batches; ++b) {
    w.batches.push_back(graphs.range(std::int64_t(b) * batch, batch));
    w.graphs += batch;
    w.nodes += w.batches.back().total_nodes();
    w.edges += w.batches.back().total_edges();
  }
  w.graphs /= batches;
  w.nodes /= batches;
  w.edges /= batches;
  return w;
}

// An entrant of a race: runs one training step on batch i.
struct Entrant {
  std::string impl;
  int threads = 1;
  std::function<void(int)> step;
  std::function<void()> before;  // e.g. set the thread count
  double best = 0;               // samples/s
};

// Steps until min_time has passed (at least 3); samples per second.
double measure(Entrant& e, const Workload& w, const Settings& s) {
  if (e.before) e.before();
  const int n = static_cast<int>(w.batches.size());
  for (int i = 0; i < n; ++i) e.step(i);  // warm-up: every buffer reaches its size
  int steps = 0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0;
  while (steps < 3 || elapsed < s.min_time) {
    e.step(steps % n);
    ++steps;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return steps * w.graphs / elapsed;
}

int usage(int code) {
  std::fprintf(code ? stderr : stdout,
               "usage: pushgn-bench-train [--batch N] [--threads N] [--min-time S] [--rounds N] [--no-torch]\n"
               "                          [--json FILE] [--full] [--memory-limit 2G] [--plan]\n"
               "Training steps per second of the paper model (native fp32 vs LibTorch at every thread count,\n"
               "the FMA peak in the same rounds), on batches of 1-5 and of 6-10 random boxes. The default\n"
               "(batch 256, one round of at least 1 s per entrant) finishes in under 2 minutes on 2 cores\n"
               "within 2 GiB; --full is the earlier sweep (3 rounds of 2 s; give --full before --rounds or\n"
               "--min-time to override either).\n"
               "Before each workload and implementation its memory is estimated; one that would not fit in\n"
               "MemAvailable (or --memory-limit for the whole process) is skipped with a line saying so and\n"
               "listed under \"skipped\" in the JSON. --plan prints the estimates and exits.\n");
  return code;
}

}  // namespace
}  // namespace pushgn::bench

int main(int argc, char** argv) {
  using namespace pushgn;
  using namespace pushgn::bench;
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) std::exit(usage(2));
      return argv[++i];
    };
    try {
      if (a == "--batch") {
        s.batch = std::stoi(value());
      } else if (a == "--threads") {
        s.threads = std::stoi(value());
      } else if (a == "--min-time") {
        s.min_time = std::stod(value());
      } else if (a == "--rounds") {
        s.rounds = std::stoi(value());
      } else if (a == "--no-torch") {
        s.torch = false;
      } else if (a == "--full") {
        s.min_time = 2.0, s.rounds = 3;
      } else if (a == "--plan") {
        s.plan = true;
      } else if (a == "--memory-limit") {
        s.memory_limit = parse_bytes(value());
      } else if (a == "--json") {
        s.json_path = value();
      } else if (a == "--help" || a == "-h") {
        return usage(0);
      } else {
        std::fprintf(stderr, "pushgn-bench-train: unknown option %s\n", a.c_str());
        return usage(2);
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "pushgn-bench-train: bad value for %s\n", a.c_str());
      return 2;
    }
  }
  if (s.batch < 2 || s.rounds < 1 || !(s.min_time > 0)) {
    std::fprintf(stderr, "pushgn-bench-train: --batch must be >= 2, --rounds >= 1, --min-time > 0\n");
    return 2;
  }
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  const int threads = s.threads > 0 ? s.threads : cores;
  const Architecture arch = train::canonical_paper();

  const MemoryLimit memory = MemoryLimit::of(s.memory_limit);
  bool with_torch = s.torch;
#if !PUSHGN_BENCH_TORCH
  with_torch = false;
#endif
  json rows = json::array(), skipped = json::array();
  if (s.plan) {
    json cases = json::array();
    std::printf("%-7s %-12s %8s %14s  %s\n", "objects", "impl", "batch", "estimate", "runs");
    for (const auto& [lo, hi] : {std::pair{1, 5}, std::pair{6, 10}}) {
      const std::string objects = std::to_string(lo) + "-" + std::to_string(hi);
      const BatchShape shape = workload_shape(lo, hi, s.batch);
      const std::int64_t common = workload_bytes(shape);
      const bool base = fits(memory, common, objects, "workload", skipped);
      std::vector<std::pair<std::string, std::int64_t>> needs{{"native-fp32", native_train_bytes(arch, shape)}};
      if (with_torch) needs.push_back({"libtorch", torch_train_bytes(arch, shape) + common / 2});
      for (const auto& [impl, bytes] : needs) {
        // LibTorch's entrant is checked beside the native one's buffers, as in the run.
        const std::int64_t beside = impl == "libtorch" ? needs[0].second : 0;
        const bool ok = base && fits(memory, common + beside + bytes, objects, impl, skipped);
        std::printf("%-7s %-12s %8d %14s  %s\n", objects.c_str(), impl.c_str(), s.batch,
                    format_bytes(double(bytes)).c_str(), ok ? "yes" : "skipped (memory)");
        cases.push_back({{"objects", objects},
                         {"impl", impl},
                         {"batch", s.batch},
                         {"workload_bytes", common},
                         {"estimated_bytes", bytes},
                         {"fits", ok}});
      }
    }
    const json doc{{"cases", cases}, {"skipped", skipped}, {"memory_limit_source", memory.source()}};
    if (!s.json_path.empty()) std::ofstream(s.json_path) << doc.dump(1) << "\n";
    return 0;
  }
  std::printf("%-7s %-16s %8s %12s %9s %6s\n", "objects", "impl", "batch", "samples/s", "GFLOP/s", "peak");
  for (const auto& [lo, hi] : {std::pair{1, 5}, std::pair{6, 10}}) {
    const std::string objects = std::to_string(lo) + "-" + std::to_string(hi);
    const BatchShape shape = workload_shape(lo, hi, s.batch);
    if (!fits(memory, workload_bytes(shape), objects, "workload", skipped)) continue;
    const Workload w = make_workload(lo, hi, s.batch, 8, 7 + static_cast<std::uint64_t>(lo));
    // Forward, input gradient and weight gradient: three products of every layer's size.
    const double flops = 3 * pushgn::detail::forward_flops(arch, w.nodes, w.edges, w.graphs, true);

    std::vector<Entrant> entrants;
    // Entrants are made one at a time and keep their buffers: each is checked against what is left.
    if (!fits(memory, native_train_bytes(arch, shape), objects, "native-fp32", skipped)) continue;
    auto native = std::make_shared<train::native::Network<float>>(
        arch, w.norm, std::make_unique<train::native::KernelDense>(threads));
    auto adam = std::make_shared<train::native::Adam<float>>(native->parameters().size());
    entrants.push_back({"native-fp32",
                        threads,
                        [native, adam, &w](int i) {
                          native->train_step(w.batches[i]);
                          adam->step(native->parameters(), native->gradients(), 1e-5);
                        },
                        {}});
#if PUSHGN_BENCH_TORCH
    // LibTorch's autograd frees a step's tensors at its end; its need is checked beside the
    // native trainer's, which stays allocated.
    if (s.torch &&
        fits(memory, torch_train_bytes(arch, shape) + workload_bytes(shape) / 2 + native_train_bytes(arch, shape),
             objects, "libtorch", skipped)) {
      auto tensors = std::make_shared<std::vector<train::TrainingBatch>>();
      for (const PushBatch& b : w.batches) tensors->push_back(train::to_tensors(b));
      auto net = std::make_shared<train::GraphNetwork>(arch, w.norm);
      (*net)->train();
      auto opt = std::make_shared<torch::optim::Adam>((*net)->parameters(), torch::optim::AdamOptions(1e-5));
      for (int t = 1; t <= cores; ++t) {
        entrants.push_back({"libtorch", t,
                            [net, opt, tensors](int i) {
                              const train::TrainingBatch& b = (*tensors)[i];
                              const train::NetworkOutput y = (*net)->forward(b.input);
                              const train::NetworkOutput t = (*net)->targets(b.input, b.after_nodes, b.after_edges);
                              torch::Tensor loss = torch::mse_loss(y.nodes.narrow(1, 0, kNodeFeatures - 3),
                                                                   t.nodes.narrow(1, 0, kNodeFeatures - 3));
                              if (y.edges.size(0) > 0) loss = loss + torch::mse_loss(y.edges, t.edges);
                              opt->zero_grad();
                              loss.backward();
                              opt->step();
                            },
                            [t] { torch::set_num_threads(t); }});
      }
    }
#endif
    double peak = 0;
    for (int r = 0; r < s.rounds; ++r) {
      for (Entrant& e : entrants) e.best = std::max(e.best, measure(e, w, s));
      peak = std::max(peak, fma_gflops(false, cores, 0.5));
    }
    // LibTorch: its best thread count.
    const Entrant* best_torch = nullptr;
    for (const Entrant& e : entrants) {
      if (e.impl == "libtorch" && (best_torch == nullptr || e.best > best_torch->best)) best_torch = &e;
    }
    for (const Entrant& e : entrants) {
      const double gflops = e.best / w.graphs * flops * 1e-9;
      std::printf("%-7s %-16s %8d %12.0f %9.1f %5.1f%%\n", w.objects.c_str(),
                  (e.impl + " (" + std::to_string(e.threads) + ")").c_str(), s.batch, e.best, gflops,
                  100 * gflops / peak);
      rows.push_back({{"impl", e.impl},
                      {"threads", e.threads},
                      {"objects", w.objects},
                      {"batch", s.batch},
                      {"samples_per_s", e.best},
                      {"gflops", gflops},
                      {"peak_fraction", gflops / peak},
                      {"best_libtorch", &e == best_torch}});
    }
    if (best_torch != nullptr) {
      std::printf("%-7s native-fp32 vs LibTorch (%d threads): %.2fx\n", w.objects.c_str(), best_torch->threads,
                  entrants[0].best / best_torch->best);
    }
    std::printf("%-7s FMA peak: %.0f GFLOP/s (%s, %d threads); %.1f MFLOP per sample per step\n", w.objects.c_str(),
                peak, fma_instruction(), cores, flops / w.graphs * 1e-6);
    rows.push_back({{"impl", "fma-peak"}, {"objects", w.objects}, {"gflops", peak}});
    std::fflush(stdout);
  }
  if (!s.json_path.empty()) {
    std::ofstream f(s.json_path);
    f << json{{"rows", rows},
              {"version", kVersion},
              {"skipped", skipped},
              {"memory",
               {{"limit_bytes", memory.bytes}, {"limit_source", memory.source()}, {"peak_rss_bytes", peak_rss()}}}}
             .dump(1)
      << "\n";
    if (!f) {
      std::fprintf(stderr, "pushgn-bench-train: cannot write %s\n", s.json_path.c_str());
      return 1;
    }
  }
  return 0;
}
