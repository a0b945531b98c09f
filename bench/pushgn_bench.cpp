// pushgn-bench: speed of the model on batches of push candidates, side by side in one process:
// pushgn fp32 and bf16 (the public Predictor), LibTorch running the same folded model, and the
// reference forward; the machine's FMA peak measured in the same run; the process block's rate
// alone; and the receiver-sum aggregation against SuiteSparse. Prints a table; --json writes
// the rows. Not a test: figures depend on the machine and its load. Without arguments a
// representative run (under 2 minutes on 2 cores, within 2 GiB); --full the whole sweep. Before
// every case each implementation's memory is estimated (memory_plan.hpp) and one that would not
// fit is skipped with a line saying so; --plan prints the estimates and exits.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_scenes.hpp"
#include "exec/forward_flops.hpp"
#include "kernel_peak.hpp"
#include "memory_plan.hpp"
#include "pushgn/kernels/table.hpp"
#include "pushgn/pushgn.hpp"
#if PUSHGN_BENCH_TORCH
#include "pushgn_bench_torch.hpp"
#endif
#if PUSHGN_BENCH_ONEDNN
#include "pushgn_bench_onednn.hpp"
#endif
#if PUSHGN_BENCH_SUITESPARSE
#include "kernel_suitesparse.hpp"
#endif

namespace pushgn::bench {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// The representative default run and the full sweep (--full); explicit options override either.
struct Sweep {
  std::vector<int> objects, batches;
  double min_time, budget;
};
const Sweep kDefaultSweep{{1, 5, 10}, {1, 200}, 0.25, 2.0};
const Sweep kFullSweep{{1, 2, 3, 4, 5, 10, 20}, {1, 200, 1000, 5000}, 1.0, 20.0};

struct Settings {
  std::vector<int> objects;        // default: the sweep's
  std::vector<int> batches;        // default: the sweep's
  std::vector<int> torch_threads;  // default: 1..cores
  int threads = 0;                 // pushgn threads; 0: all cores
  double min_time = -1;            // seconds of repeats per measurement (at least 3 runs); < 0: the sweep's
  int max_runs = 50;
  double budget = -1;  // skip a measurement whose single run is expected to take longer; < 0: the sweep's
  bool torch = true, onednn = true, reference = true, aggregation = true, process = true;
  bool cpu_clock = false;         // time by the calling thread's CPU time (everything single-threaded)
  bool full = false;              // the full sweep's defaults
  bool plan = false;              // print every case's memory estimate and exit
  std::int64_t memory_limit = 0;  // bytes; 0: MemAvailable
  MemoryLimit memory;
  std::string json_path, weights;
  std::uint64_t seed = 1;
};

// A case or implementation left out: for memory (estimated over the room) or for time (the budget).
struct Skip {
  std::string section;  // "model", "process_block" or "aggregation"
  int objects = 0, batch = 0;
  std::string impl, reason;
  std::int64_t estimated_bytes = 0, room_bytes = 0;
  json to_json() const {
    return {{"section", section},
            {"objects", objects},
            {"batch", batch},
            {"impl", impl},
            {"reason", reason},
            {"estimated_bytes", estimated_bytes},
            {"room_bytes", room_bytes > 0 && room_bytes < INT64_MAX ? json(room_bytes) : json(nullptr)}};
  }
};
std::vector<Skip> skipped;

// One implementation's estimated need in a case (memory_plan.hpp) and whether it is run.
struct Need {
  std::string impl;
  std::int64_t bytes = 0;
  bool fits = true;
};

// Headroom on the estimates: measured peaks came within -13 % .. +6 % of them (docs/performance.md,
// "Memory"; the allocator keeps freed blocks under 32 MiB in its heap).
constexpr double kHeadroom = 1.25;

// Decides which implementations of a case fit in `room`: the batch and the first entry (the one
// the others are checked against) or nothing, then each further one in order while the sum, with
// kHeadroom, fits. Prints a line for each one left out and records it.
std::vector<Need> fit(const std::string& section, int objects, int batch, std::int64_t common, std::vector<Need> needs,
                      std::int64_t room, const Settings& s, bool record = true) {
  std::int64_t used = common;
  for (std::size_t i = 0; i < needs.size(); ++i) {
    Need& n = needs[i];
    n.fits = kHeadroom * double(used + n.bytes) <= double(room) && (i == 0 || needs[0].fits);
    if (n.fits) {
      used += n.bytes;
      continue;
    }
    if (!record) continue;
    std::fprintf(
        stderr,
        "pushgn-bench: skipped %s at %d objects, batch %d: needs about %s (with the batch and 25 %% headroom), "
        "%s free (%s)\n",
        n.impl.c_str(), objects, batch, format_bytes(kHeadroom * double(common + n.bytes)).c_str(),
        format_bytes(double(room) - kHeadroom * double(used - common)).c_str(), s.memory.source());
    skipped.push_back({section, objects, batch, n.impl, "memory", common + n.bytes, room});
  }
  return needs;
}

// One implementation in a race: a warm-up run, then timed runs; best is the fastest timed run.
struct Entrant {
  std::string impl;
  int threads = 0;
  std::function<void()> run;
  double warmup = 0, best = INFINITY, total = 0;
  int timed = -1;                  // -1 until the warm-up ran
  std::vector<double> times = {};  // of the timed runs

  // Median of the timed runs (the warm-up when there are none).
  double median() const {
    if (times.empty()) return warmup;
    std::vector<double> t = times;
    std::sort(t.begin(), t.end());
    return t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
  }

  // Enough runs: max_runs timed; a warm-up over the budget (then it is the figure); 2 timed runs
  // and min_time seconds; or one timed run of an entrant slower than min_time.
  bool done(const Settings& s) const {
    if (timed < 0) return false;
    return timed >= s.max_runs || warmup > s.budget || (timed >= 2 && total >= s.min_time) ||
           (timed >= 1 && warmup >= s.min_time);
  }
};

// One run of an entrant, timed (the first is its warm-up).
void run_once(Entrant& e, const Settings& s) {
  const auto t0 = Clock::now();
  const double c0 = s.cpu_clock ? thread_cpu_seconds() : 0.0;
  e.run();
  const double t = s.cpu_clock ? thread_cpu_seconds() - c0 : std::chrono::duration<double>(Clock::now() - t0).count();
  if (e.timed < 0) {
    e.warmup = t;
  } else {
    e.best = std::min(e.best, t);
    e.total += t;
    e.times.push_back(t);
  }
  ++e.timed;
}

// Each entrant's turn in a round lasts up to this long (one run of an entrant slower than it):
// the thread pool an entrant leaves spinning (oneDNN's OpenMP team polls for a while after each
// call) then slows only the first runs of the next entrant's turn, not every run of it; at batch 1
// one run per turn measured pushgn 28 % slower beside oneDNN than alone.
constexpr double kTurnSeconds = 0.02;

// Runs the entrants in rounds, one turn each per round, so that load changes on a shared machine
// hit all of them alike.
void race(std::vector<Entrant>& entrants, const Settings& s) {
  for (bool more = true; more;) {
    more = false;
    for (Entrant& e : entrants) {
      // A turn also ends after a fifth of the entrant's runs, so that even fast entrants (batch 1
      // under the default --max-runs) are spread over several rounds.
      const int most = std::max(1, s.max_runs / 5);
      const auto turn = Clock::now();
      for (int runs = 0;
           runs < most && !e.done(s) && std::chrono::duration<double>(Clock::now() - turn).count() < kTurnSeconds;
           ++runs) {
        run_once(e, s);
        more = true;
      }
    }
  }
  for (Entrant& e : entrants) {
    if (e.timed == 0) e.best = e.warmup;
  }
}

// The best time of a single function (warm-up, then repeats as in race()).
double best_time(const std::function<void()>& fn, const Settings& s) {
  std::vector<Entrant> one{{"", 0, fn}};
  race(one, s);
  return one[0].best;
}

// The FMA peak as measured in one race (fp32 and bf16, all cores).
struct Peak {
  double fp32 = 0, bf16 = 0;
  void merge(const Peak& o) { fp32 = std::max(fp32, o.fp32), bf16 = std::max(bf16, o.bf16); }
};

// Two entrants that measure the FMA peak under the same load as the implementations they race
// with (each run about as long as a short model run).
void add_peak_entrants(std::vector<Entrant>& race_of, Peak& peak, int cores, bool cpu_clock) {
  race_of.push_back({"fma-peak-fp32", cores, [&peak, cores, cpu_clock] {
                       peak.fp32 = std::max(peak.fp32, fma_gflops(false, cores, 0.02, cpu_clock));
                     }});
  race_of.push_back({"fma-peak-bf16", cores, [&peak, cores, cpu_clock] {
                       peak.bf16 = std::max(peak.bf16, fma_gflops(true, cores, 0.02, cpu_clock));
                     }});
}

struct Row {
  int objects = 0, batch = 0, threads = 0;
  std::string impl;
  double seconds = 0, flops = 0;
  bool bf16 = false;  // measured against the bf16 peak
  bool int8 = false;  // no int8 peak is measured: no peak fraction
  Peak race_peak;     // measured in the same race
  double median_seconds = 0;
  int runs = 0;
  std::int64_t estimated_bytes = 0;  // memory_plan.hpp's estimate for this implementation and batch
  double gflops() const { return flops / seconds * 1e-9; }
  // Against the machine's peak: the best the microbenchmark reached in any race of the run.
  double peak_fraction(const Peak& machine) const {
    const double pk = int8 ? 0.0 : (bf16 ? machine.bf16 : machine.fp32);
    return pk > 0 ? gflops() / pk : NAN;
  }
  json to_json(const Peak& machine) const {
    const double f = peak_fraction(machine);
    return {{"objects", objects},
            {"batch", batch},
            {"impl", impl},
            {"threads", threads},
            {"ms_per_batch", seconds * 1e3},
            {"candidates_per_s", batch / seconds},
            {"gflops", gflops()},
            {"peak_fraction", std::isnan(f) ? json(nullptr) : json(f)},
            {"race_peak_gflops", int8 ? json(nullptr) : json(bf16 ? race_peak.bf16 : race_peak.fp32)},
            {"ms_median", median_seconds * 1e3},
            {"runs", runs},
            {"estimated_bytes", estimated_bytes}};
  }
};

std::vector<int> parse_list(const char* text) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::atoi(item.c_str()));
  return out;
}

int usage(int code) {
  std::fputs(
      "usage: pushgn-bench [--json FILE] [--full] [--objects 1,2,5] [--batches 1,200] [--threads T]\n"
      "                    [--torch-threads 1,2] [--min-time S] [--max-runs R] [--budget S]\n"
      "                    [--weights W.pgnw] [--seed N] [--no-torch] [--no-onednn] [--no-reference]\n"
      "                    [--no-aggregation] [--no-process] [--cpu-clock] [--memory-limit 2G] [--plan]\n"
      "Without options a representative run, under 2 minutes on 2 cores within 2 GiB: 1, 5 and 10\n"
      "objects x batch 1, 200 and 1000 (--min-time 0.25, --budget 2), the process block at 200 and\n"
      "1000, the receiver sums. --full is the whole sweep: 1-5, 10 and 20 objects x batch 1, 200,\n"
      "1000 and 5000 (--min-time 1, --budget 20). Before every case each implementation's memory is\n"
      "estimated from the buffers it allocates; one that would not fit in MemAvailable (or in\n"
      "--memory-limit for the whole process) is skipped with a line saying so, and listed under\n"
      "\"skipped\" in the JSON. --plan prints every case's estimates and exits (nothing is timed).\n"
      "Times the paper model (random weights unless --weights) on one scene of N objects with B\n"
      "candidate pushes: pushgn fp32/bf16 on T threads (default all cores), LibTorch and oneDNN\n"
      "(where built; oneDNN in fp32, and in bf16 beside pushgn bf16) with each thread count (best\n"
      "reported), the reference forward; the best of repeated runs each.\n"
      "gflops counts the FLOPs pushgn executes for the batch (the first core layers split per\n"
      "node and graph) for every implementation: a rate of useful work; peak_fraction divides it\n"
      "by the FMA peak (bf16 rows: the bf16 peak): the best of the microbenchmark, which runs in\n"
      "every race, interleaved with the implementations. --cpu-clock runs everything on one\n"
      "thread and times it by that thread's CPU time, which leaves out the time slices other\n"
      "processes take on a shared machine (peak: one core).\n",
      code == 0 ? stdout : stderr);
  return code;
}

bool parse(int argc, char** argv, Settings& s) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) std::exit(usage(2));
      return argv[++i];
    };
    if (a == "--json")
      s.json_path = value();
    else if (a == "--objects")
      s.objects = parse_list(value());
    else if (a == "--batches")
      s.batches = parse_list(value());
    else if (a == "--threads")
      s.threads = std::atoi(value());
    else if (a == "--torch-threads")
      s.torch_threads = parse_list(value());
    else if (a == "--min-time")
      s.min_time = std::atof(value());
    else if (a == "--max-runs")
      s.max_runs = std::atoi(value());
    else if (a == "--budget")
      s.budget = std::atof(value());
    else if (a == "--weights")
      s.weights = value();
    else if (a == "--seed")
      s.seed = std::strtoull(value(), nullptr, 10);
    else if (a == "--no-torch")
      s.torch = false;
    else if (a == "--no-onednn")
      s.onednn = false;
    else if (a == "--no-reference")
      s.reference = false;
    else if (a == "--no-aggregation")
      s.aggregation = false;
    else if (a == "--no-process")
      s.process = false;
    else if (a == "--cpu-clock")
      s.cpu_clock = true;
    else if (a == "--full")
      s.full = true;
    else if (a == "--plan")
      s.plan = true;
    else if (a == "--memory-limit") {
      try {
        s.memory_limit = parse_bytes(value());
      } catch (const Error& e) {
        std::fprintf(stderr, "pushgn-bench: --memory-limit: %s\n", e.what());
        return false;
      }
    } else if (a == "--help" || a == "-h")
      std::exit(usage(0));
    else
      return false;
  }
  const Sweep& sweep = s.full ? kFullSweep : kDefaultSweep;
  if (s.objects.empty()) s.objects = sweep.objects;
  if (s.batches.empty()) s.batches = sweep.batches;
  if (s.min_time < 0) s.min_time = sweep.min_time;
  if (s.budget < 0) s.budget = sweep.budget;
  for (int x : s.objects)
    if (x < 1) return false;
  for (int x : s.batches)
    if (x < 1) return false;
  if (s.cpu_clock) s.threads = 1, s.torch_threads = {1};
  return s.threads >= 0 && s.max_runs >= 1;
}

// Largest |theirs - ours| / (1 + |ours|) over node outputs (a peer's, or another precision's);
// infinite if the sizes differ.
double largest_difference(const std::vector<float>& theirs, const std::vector<float>& ours) {
  double worst = theirs.size() == ours.size() ? 0 : INFINITY;
  for (std::size_t i = 0; i < theirs.size() && i < ours.size(); ++i) {
    worst = std::max(worst, double(std::abs(theirs[i] - ours[i])) / (1 + std::abs(ours[i])));
  }
  return worst;
}

// Expected seconds of one run at `flops` for an implementation last seen at `rate` FLOP/s.
bool over_budget(double flops, double rate, const Settings& s) { return rate > 0 && flops / rate > s.budget; }

// Which peers a run has (built, asked for, able to run the model).
struct Peers {
  bool bf16 = false, torch = false, onednn = false, onednn16 = false, reference = false;
  static Peers of(const ModelParams& params, const Settings& s) {
    Peers p;
    p.bf16 = kernels::best_isa() >= kernels::Isa::avx512bf16;
#if PUSHGN_BENCH_TORCH
    p.torch = s.torch;
#endif
#if PUSHGN_BENCH_ONEDNN
    p.onednn = s.onednn && !params.arch.pusher_inputs;
    p.onednn16 = p.onednn && p.bf16;
#endif
    (void)params;
    p.reference = s.reference;
    return p;
  }
};

// The implementations of a model case, in the order fit() takes them (pushgn fp32 first: every
// peer is checked against it), with their estimated bytes.
std::vector<Need> model_needs(const Architecture& a, const BatchShape& shape, int cores, int threads, const Peers& p) {
  std::vector<Need> needs{{"pushgn-fp32", pushgn_bytes(a, shape, threads)}};
  if (p.bf16) needs.push_back({"pushgn-bf16", pushgn_bytes(a, shape, threads)});
  if (p.bf16) needs.push_back({"pushgn-int8", pushgn_bytes(a, shape, threads)});
  if (p.torch) needs.push_back({"libtorch", torch_forward_bytes(a, shape)});
  if (p.onednn) needs.push_back({"onednn-fp32", onednn_bytes(a, shape, cores, false)});
  if (p.onednn16) needs.push_back({"onednn-bf16", onednn_bytes(a, shape, cores, true)});
  if (p.reference) needs.push_back({"reference", reference_bytes(a, shape)});
  return needs;
}

// Whether `impl` is in `needs` and fits (estimate for it: `bytes`).
bool fits(const std::vector<Need>& needs, const std::string& impl, std::int64_t* bytes = nullptr) {
  for (const Need& n : needs) {
    if (n.impl != impl) continue;
    if (bytes != nullptr) *bytes = n.bytes;
    return n.fits;
  }
  return false;
}

// The process block's case at batch b: two pushgn Predictors (10 steps and 1) per precision, one at a time.
std::vector<Need> process_needs(const Architecture& a, int batch, int threads) {
  return {{"pushgn-process", 2 * pushgn_bytes(a, BatchShape::complete(5, batch), threads)}};
}

// The receiver-sum section's largest case: 1000 graphs of 20 objects, complete.
std::int64_t aggregation_need() { return aggregation_bytes(20000, 20000LL * 19); }

// Records a measurement left out for time (--budget).
void skip_for_time(const std::string& impl, int n, int b) { skipped.push_back({"model", n, b, impl, "time", 0, 0}); }

// Model speed rows: every implementation raced on the same batches.
std::vector<Row> model_rows(const ModelParams& params, int cores, int threads, const Settings& s) {
  std::vector<Row> rows;
  const bool bf16 = kernels::best_isa() >= kernels::Isa::avx512bf16;
  // Timings, not predictions: a --weights model runs at every --objects, trained on it or not.
  const auto timing = [](int t, Precision precision, bool reference = false) {
    PredictorOptions o{t, Isa::automatic, precision, reference};
    o.allow_untrained_object_counts = true;
    return o;
  };
  const Peers peers = Peers::of(params, s);
  Predictor fp32(Model(params), timing(threads, Precision::fp32));
  std::optional<Predictor> half;
  if (bf16) half.emplace(Model(params), timing(threads, Precision::bf16));
  std::optional<Predictor> quarter;  // int8, where the kernels have VNNI (the same level as bf16's)
  if (bf16) quarter.emplace(Model(params), timing(threads, Precision::int8));
  Predictor reference(Model(params), timing(1, Precision::fp32, true));
#if PUSHGN_BENCH_TORCH
  TorchPeer torch(params);
#endif
#if PUSHGN_BENCH_ONEDNN
  // The peer writes the paper's 15 input columns only: a model with pusher inputs is raced without it.
  const bool use_onednn = s.onednn && !params.arch.pusher_inputs;
  if (s.onednn && !use_onednn)
    std::fprintf(stderr, "pushgn-bench: no oneDNN rows: its peer does not read pusher inputs\n");
  std::optional<OnednnPeer> onednn;
  if (use_onednn) onednn.emplace(params);
  std::optional<OnednnPeer> onednn16;  // beside pushgn-bf16, where oneDNN has a bf16 matmul
  if (use_onednn && bf16) onednn16.emplace(params, true);
  double onednn_rate = 0, onednn16_rate = 0;
#endif
  std::vector<int> torch_threads = s.torch_threads;
  if (torch_threads.empty()) {
    for (int t = 1; t <= cores; ++t) torch_threads.push_back(t);
  }
  double torch_rate = 0, reference_rate = 5e9;  // last seen FLOP/s, for the budget
  for (int n : s.objects) {
    std::mt19937_64 rng(s.seed + n);
    const Scene scene = random_scene(n, rng);
    for (int b : s.batches) {
      const std::vector<Push> pushes = random_pushes(scene, b, rng);
      const BatchShape shape = BatchShape::complete(n, b);
      const std::vector<Need> needs = fit("model", n, b, graph_batch_bytes(shape),
                                          model_needs(params.arch, shape, cores, threads, peers), s.memory.room(), s);
      if (!fits(needs, "pushgn-fp32")) continue;  // the whole case: nothing to check the peers against
      const GraphBatch batch = build_push_graphs(scene, pushes);
      const double flops =
          detail::forward_flops(params.arch, batch.total_nodes(), batch.total_edges(), batch.graphs(), true);
      GraphPrediction out, out16, out8, out_ref;
      std::vector<Entrant> race_of;
      race_of.push_back({"pushgn-fp32", threads, [&] { fp32.predict_graphs(batch, out); }});
      if (half && fits(needs, "pushgn-bf16"))
        race_of.push_back({"pushgn-bf16", threads, [&] { half->predict_graphs(batch, out16); }});
      const bool with_int8 = quarter && fits(needs, "pushgn-int8");
      if (with_int8) race_of.push_back({"pushgn-int8", threads, [&] { quarter->predict_graphs(batch, out8); }});
#if PUSHGN_BENCH_TORCH
      if (s.torch && fits(needs, "libtorch") && over_budget(flops, torch_rate, s)) skip_for_time("libtorch", n, b);
      const bool with_torch = s.torch && fits(needs, "libtorch") && !over_budget(flops, torch_rate, s);
      if (with_torch) {
        torch.prepare(batch);
        for (int t : torch_threads) {
          race_of.push_back({"libtorch", t, [&torch, t] {
                               TorchPeer::set_threads(t);
                               torch.run();
                             }});
        }
      }
#endif
#if PUSHGN_BENCH_ONEDNN
      if (onednn && fits(needs, "onednn-fp32") && over_budget(flops, onednn_rate, s))
        skip_for_time("onednn-fp32", n, b);
      const bool with_onednn = onednn && fits(needs, "onednn-fp32") && !over_budget(flops, onednn_rate, s);
      if (with_onednn) {
        onednn->prepare(batch);
        for (int t : torch_threads) {
          race_of.push_back({"onednn-fp32", t, [&onednn, t] {
                               OnednnPeer::set_threads(t);
                               onednn->run();
                             }});
        }
      }
      if (onednn16 && fits(needs, "onednn-bf16") && over_budget(flops, onednn16_rate, s))
        skip_for_time("onednn-bf16", n, b);
      bool with_onednn16 =
          onednn16 && fits(needs, "onednn-bf16") && fits(needs, "pushgn-bf16") && !over_budget(flops, onednn16_rate, s);
      if (with_onednn16) {
        try {
          onednn16->prepare(batch);
        } catch (const std::runtime_error& e) {
          std::fprintf(stderr, "note: no oneDNN bf16 row (%s)\n", e.what());
          onednn16.reset();
          with_onednn16 = false;
        }
      }
      if (with_onednn16) {
        for (int t : torch_threads) {
          race_of.push_back({"onednn-bf16", t, [&onednn16, t] {
                               OnednnPeer::set_threads(t);
                               onednn16->run();
                             }});
        }
      }
#endif
      if (s.reference && fits(needs, "reference")) {
        if (over_budget(flops, reference_rate, s))
          skip_for_time("reference", n, b);
        else
          race_of.push_back({"reference", 1, [&] { reference.predict_graphs(batch, out_ref); }});
      }
      Peak peak;
      add_peak_entrants(race_of, peak, s.cpu_clock ? 1 : cores, s.cpu_clock);
      race(race_of, s);
      std::fprintf(stderr, "  %d objects, batch %d done\n", n, b);
      // One row per implementation: the best thread count for LibTorch.
      for (const Entrant& e : race_of) {
        if (e.impl.starts_with("fma-peak")) continue;
        auto same = std::find_if(rows.begin(), rows.end(),
                                 [&](const Row& r) { return r.objects == n && r.batch == b && r.impl == e.impl; });
        if (same != rows.end()) {
          if (e.best < same->seconds) {
            same->seconds = e.best, same->threads = e.threads, same->median_seconds = e.median();
            same->runs = static_cast<int>(e.times.size());
          }
          continue;
        }
        rows.push_back({n, b, e.threads, e.impl, e.best, flops, e.impl.ends_with("bf16"), e.impl.ends_with("int8"),
                        peak, e.median(), static_cast<int>(e.times.size())});
        fits(needs, e.impl, &rows.back().estimated_bytes);
      }
      for (const Row& r : rows) {
        if (r.objects != n || r.batch != b) continue;
        if (r.impl == "libtorch") torch_rate = flops / r.seconds;
#if PUSHGN_BENCH_ONEDNN
        if (r.impl == "onednn-fp32") onednn_rate = flops / r.seconds;
        if (r.impl == "onednn-bf16") onednn16_rate = flops / r.seconds;
#endif
        if (r.impl == "reference") reference_rate = flops / r.seconds;
      }
      if (with_int8) {  // int8 is a coarser path: report how far it is from fp32
        const double worst = largest_difference(out8.nodes, out.nodes);
        if (worst > 0.1)
          std::fprintf(stderr, "warning: pushgn int8 differs from fp32 by %g at %d objects, batch %d\n", worst, n, b);
      }
#if PUSHGN_BENCH_TORCH
      if (with_torch) {  // same model: the peer's node outputs must match pushgn's
        const double worst = largest_difference(torch.last_nodes(), out.nodes);
        if (worst > 1e-3)
          std::fprintf(stderr, "warning: LibTorch and pushgn differ by %g at %d objects, batch %d\n", worst, n, b);
      }
#endif
#if PUSHGN_BENCH_ONEDNN
      if (with_onednn) {  // every row: the peer's node outputs must match pushgn's
        const double worst = largest_difference(onednn->last_nodes(), out.nodes);
        if (worst > 1e-3) {
          std::fprintf(stderr, "error: oneDNN and pushgn differ by %g at %d objects, batch %d\n", worst, n, b);
          std::exit(1);
        }
      }
      if (with_onednn16) {  // bf16 rounds differently: as close to pushgn fp32 as pushgn bf16 is
        const double ours = largest_difference(out16.nodes, out.nodes);
        const double theirs = largest_difference(onednn16->last_nodes(), out.nodes);
        if (theirs > std::max(4 * ours, 1e-2)) {
          std::fprintf(
              stderr, "error: oneDNN bf16 differs from pushgn fp32 by %g (pushgn bf16 by %g) at %d objects, batch %d\n",
              theirs, ours, n, b);
          std::exit(1);
        }
      }
      // The peers keep every buffer of a prepared batch: give them back before the next case is
      // planned against the free memory.
      if (onednn) onednn->release();
      if (onednn16) onednn16->release();
#endif
#if PUSHGN_BENCH_TORCH
      torch.release();
#endif
      malloc_trim(0);
    }
  }
  return rows;
}

void print_rows(const std::vector<Row>& rows, const Peak& machine) {
  std::printf("\n%7s %6s  %-12s %3s %11s %13s %8s %6s %9s %10s\n", "objects", "batch", "impl", "thr", "ms/batch",
              "candidates/s", "GFLOP/s", "peak", "vs torch", "vs oneDNN");
  for (const Row& r : rows) {
    // pushgn bf16 against oneDNN bf16, int8 against oneDNN's faster row, the rest against oneDNN fp32.
    const bool half = r.impl.ends_with("bf16"), quarter = r.impl.ends_with("int8");
    const char* dnn = half ? "onednn-bf16" : "onednn-fp32";
    double torch_seconds = 0, onednn_seconds = 0;
    for (const Row& t : rows) {
      if (t.objects != r.objects || t.batch != r.batch) continue;
      if (t.impl == "libtorch") torch_seconds = t.seconds;
      if (quarter && t.impl.starts_with("onednn")) {
        onednn_seconds = onednn_seconds > 0 ? std::min(onednn_seconds, t.seconds) : t.seconds;
      } else if (t.impl == dnn) {
        onednn_seconds = t.seconds;
      }
    }
    char ratio[32] = "", ratio_dnn[32] = "";
    if (torch_seconds > 0 && r.impl != "libtorch")
      std::snprintf(ratio, sizeof ratio, "%.2fx", torch_seconds / r.seconds);
    if (onednn_seconds > 0 && !r.impl.starts_with("onednn"))
      std::snprintf(ratio_dnn, sizeof ratio_dnn, "%.2fx", onednn_seconds / r.seconds);
    char frac[16] = "-";
    if (!std::isnan(r.peak_fraction(machine)))
      std::snprintf(frac, sizeof frac, "%.0f%%", 100 * r.peak_fraction(machine));
    std::printf("%7d %6d  %-12s %3d %11.3f %13.0f %8.1f %6s %9s %10s\n", r.objects, r.batch, r.impl.c_str(), r.threads,
                r.seconds * 1e3, r.batch / r.seconds, r.gflops(), frac, ratio, ratio_dnn);
  }
}

// The process block alone: (time with 10 steps - time with 1 step) against the FLOPs of the
// 9 extra steps, on the paper model with 5 objects.
std::vector<Row> process_rows(int cores, int threads, const Settings& s) {
  std::vector<Row> rows;
  Architecture ten = Architecture::paper(), one = ten;
  one.steps = 1;
  const ModelParams p10 = ModelParams::random(ten, s.seed), p1 = ModelParams::random(one, s.seed);
  std::mt19937_64 rng(s.seed);
  const Scene scene = random_scene(5, rng);
  const bool bf16 = kernels::best_isa() >= kernels::Isa::avx512bf16;
  for (int b : s.batches) {
    if (b < 200) continue;
    const std::vector<Push> pushes = random_pushes(scene, b, rng);
    const BatchShape shape = BatchShape::complete(5, b);
    std::int64_t need = 0;
    if (!fits(fit("process_block", 5, b, graph_batch_bytes(shape), process_needs(ten, b, threads), s.memory.room(), s),
              "pushgn-process", &need))
      continue;
    const GraphBatch batch = build_push_graphs(scene, pushes);
    const double flops = detail::forward_flops(ten, batch.total_nodes(), batch.total_edges(), batch.graphs(), true) -
                         detail::forward_flops(one, batch.total_nodes(), batch.total_edges(), batch.graphs(), true);
    for (Precision precision : {Precision::fp32, Precision::bf16, Precision::int8}) {
      if (precision != Precision::fp32 && !bf16) continue;  // bf16 and int8 kernels need the avx512bf16 level
      Predictor a(Model(p10), PredictorOptions{threads, Isa::automatic, precision});
      Predictor c(Model(p1), PredictorOptions{threads, Isa::automatic, precision});
      GraphPrediction out;
      std::vector<Entrant> pair{{"10 steps", threads, [&] { a.predict_graphs(batch, out); }},
                                {"1 step", threads, [&] { c.predict_graphs(batch, out); }}};
      Peak peak;
      add_peak_entrants(pair, peak, s.cpu_clock ? 1 : cores, s.cpu_clock);
      race(pair, s);
      const bool half = precision == Precision::bf16, quarter = precision == Precision::int8;
      rows.push_back({5, b, threads,
                      half      ? "pushgn-bf16-process"
                      : quarter ? "pushgn-int8-process"
                                : "pushgn-fp32-process",
                      pair[0].best - pair[1].best, flops, half, quarter, peak, pair[0].median() - pair[1].median(),
                      static_cast<int>(std::min(pair[0].times.size(), pair[1].times.size())), need});
    }
    std::fprintf(stderr, "  process block, batch %d done\n", b);
  }
  return rows;
}

void print_process_rows(const std::vector<Row>& rows, const Peak& machine) {
  std::printf("\nprocess block alone (time of the 10-step model minus the 1-step model, 5 objects):\n");
  std::printf("%6s  %-20s %13s %8s %6s\n", "batch", "impl", "ms (9 steps)", "GFLOP/s", "peak");
  for (const Row& r : rows) {
    char frac[16] = "-";
    if (!std::isnan(r.peak_fraction(machine)))
      std::snprintf(frac, sizeof frac, "%.0f%%", 100 * r.peak_fraction(machine));
    std::printf("%6d  %-20s %13.3f %8.1f %6s\n", r.batch, r.impl.c_str(), r.seconds * 1e3, r.gflops(), frac);
  }
}

// Receiver sums of 96-wide edge features: segmented (receiver-major edges), gathered through a
// receiver index (any edge order), CHOLMOD and CXSparse.
json aggregation_rows(const Settings& s) {
  json rows = json::array();
  const kernels::KernelTable& kt = kernels::best_kernel_table();
  const std::int64_t room = s.memory.room();
  if (aggregation_need() > room) {
    std::fprintf(stderr, "pushgn-bench: skipped the receiver sums: they need about %s, %s free (%s)\n",
                 format_bytes(double(aggregation_need())).c_str(), format_bytes(double(room)).c_str(),
                 s.memory.source());
    skipped.push_back({"aggregation", 20, 1000, "receiver-sums", "memory", aggregation_need(), room});
    return rows;
  }
  std::printf("\nreceiver sums, 96 columns (ms per call; graphs of a batch of 1000):\n%-26s %10s %10s %10s %10s\n",
              "graphs", "segmented", "gathered", "cholmod", "cxsparse");
  struct Case {
    const char* name;
    int objects;
    double keep;  // fraction of the complete graph's edges kept (radius-limited scenes)
  };
  for (const Case& c : {Case{"complete, 5 objects", 5, 1.0}, Case{"complete, 20 objects", 20, 1.0},
                        Case{"sparse 20%, 20 objects", 20, 0.2}}) {
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<std::int32_t> receivers;
    const int graphs = 1000, nodes = graphs * c.objects;
    for (int g = 0; g < graphs; ++g) {
      for (int r = 0; r < c.objects; ++r) {
        for (int q = 0; q < c.objects; ++q) {
          if (q != r && unit(rng) < c.keep) receivers.push_back(g * c.objects + r);
        }
      }
    }
    const std::size_t edges = receivers.size(), cols = 96;
    std::vector<float> src(edges * cols), out(static_cast<std::size_t>(nodes) * cols);
    for (float& x : src) x = static_cast<float>(unit(rng));
    std::vector<std::int32_t> offsets(nodes + 1, 0), order(edges);
    for (std::int32_t r : receivers) ++offsets[r + 1];
    for (int i = 0; i < nodes; ++i) offsets[i + 1] += offsets[i];
    std::vector<std::int32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < edges; ++k) order[fill[receivers[k]]++] = static_cast<std::int32_t>(k);
    std::shuffle(order.begin(), order.end(), rng);  // edges in no particular order
    for (int i = 0; i < nodes; ++i) std::sort(order.begin() + offsets[i], order.begin() + offsets[i + 1]);
    const double seg =
        best_time([&] { kt.f32_segsum(nodes, cols, src.data(), cols, offsets.data(), nullptr, out.data(), cols); }, s);
    const double gat = best_time(
        [&] { kt.f32_segsum(nodes, cols, src.data(), cols, offsets.data(), order.data(), out.data(), cols); }, s);
    double chol = NAN, cxs = NAN;
#if PUSHGN_BENCH_SUITESPARSE
    SuiteSparseIncidence incidence(nodes, receivers);
    chol = best_time([&] { incidence.sum_cholmod(src.data(), cols, cols, out.data(), cols); }, s);
    cxs = best_time([&] { incidence.sum_cxsparse(src.data(), cols, cols, out.data(), cols); }, s);
#endif
    std::printf("%-26s %10.3f %10.3f %10.3f %10.3f\n", c.name, seg * 1e3, gat * 1e3, chol * 1e3, cxs * 1e3);
    rows.push_back({{"graphs", c.name},
                    {"edges", edges},
                    {"segmented_ms", seg * 1e3},
                    {"gathered_ms", gat * 1e3},
                    {"cholmod_ms", std::isnan(chol) ? json(nullptr) : json(chol * 1e3)},
                    {"cxsparse_ms", std::isnan(cxs) ? json(nullptr) : json(cxs * 1e3)}});
  }
  return rows;
}

// --plan: every case of the run with each implementation's estimate and whether it would run,
// judged against the room now (the run gives the peers' buffers back between cases); nothing timed.
json plan(const ModelParams& params, int cores, int threads, const Settings& s) {
  const Peers peers = Peers::of(params, s);
  const std::int64_t room = s.memory.room();
  json cases = json::array();
  std::int64_t largest = 0;  // the largest case that runs: the run's estimated peak
  std::printf("%-13s %7s %6s  %-14s %14s  %s\n", "section", "objects", "batch", "impl", "estimate", "runs");
  const auto add = [&](const std::string& section, int n, int b, std::int64_t common, const std::vector<Need>& needs) {
    std::int64_t total = common;
    json impls = json::array();
    for (const Need& x : needs) {
      std::printf("%-13s %7d %6d  %-14s %14s  %s\n", section.c_str(), n, b, x.impl.c_str(),
                  format_bytes(double(x.bytes)).c_str(), x.fits ? "yes" : "skipped (memory)");
      impls.push_back({{"impl", x.impl}, {"estimated_bytes", x.bytes}, {"fits", x.fits}});
      if (x.fits) total += x.bytes;
    }
    largest = std::max(largest, static_cast<std::int64_t>(kHeadroom * double(total)));
    cases.push_back({{"section", section},
                     {"objects", n},
                     {"batch", b},
                     {"batch_bytes", common},
                     {"estimated_bytes", total},
                     {"impls", impls}});
  };
  for (int n : s.objects) {
    for (int b : s.batches) {
      const BatchShape shape = BatchShape::complete(n, b);
      add("model", n, b, graph_batch_bytes(shape),
          fit("model", n, b, graph_batch_bytes(shape), model_needs(params.arch, shape, cores, threads, peers), room,
              s));
    }
  }
  if (s.process) {
    for (int b : s.batches) {
      if (b < 200) continue;
      const BatchShape shape = BatchShape::complete(5, b);
      add("process_block", 5, b, graph_batch_bytes(shape),
          fit("process_block", 5, b, graph_batch_bytes(shape), process_needs(Architecture::paper(), b, threads), room,
              s));
    }
  }
  if (s.aggregation) {
    add("aggregation", 20, 1000, 0, fit("aggregation", 20, 1000, 0, {{"receiver-sums", aggregation_need()}}, room, s));
  }
  std::printf("largest case that runs: about %s with 25 %% headroom; room: %s (%s); resident now: %s\n",
              format_bytes(double(largest)).c_str(), format_bytes(double(room)).c_str(), s.memory.source(),
              format_bytes(double(current_rss())).c_str());
  return {{"room_bytes", room < INT64_MAX ? json(room) : json(nullptr)},
          {"memory_limit_source", s.memory.source()},
          {"resident_bytes", current_rss()},
          {"largest_case_bytes", largest},
          {"cases", cases},
          {"skipped", json::array()}};
}

}  // namespace
}  // namespace pushgn::bench

int main(int argc, char** argv) {
  using namespace pushgn;
  using namespace pushgn::bench;
  Settings s;
  if (!parse(argc, argv, s)) return usage(2);
  try {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int threads = s.threads > 0 ? s.threads : cores;
    const ModelParams params =
        s.weights.empty() ? ModelParams::random(Architecture::paper(), s.seed) : Model::load(s.weights).params();
    s.memory = MemoryLimit::of(s.memory_limit);
    if (s.plan) {
      json doc = plan(params, cores, threads, s);
      for (const Skip& k : skipped) doc["skipped"].push_back(k.to_json());
      if (!s.json_path.empty()) {
        std::ofstream f(s.json_path);
        f << doc.dump(2) << "\n";
        if (!f) throw Error(s.json_path + ": cannot write");
      }
      return 0;
    }
    std::printf("pushgn-bench: %d cores, pushgn on %d threads, ISA %s (CPU features: %s)", cores, threads,
                isa_name(best_isa()), cpu_feature_names().c_str());
#if PUSHGN_BENCH_TORCH
    std::printf(", LibTorch %s", TorchPeer::version());
#else
    std::printf(", LibTorch peer not built");
#endif
#if PUSHGN_BENCH_ONEDNN
    std::printf(", %s", OnednnPeer::version().c_str());
#else
    std::printf(", oneDNN peer not built");
#endif
    std::printf("\nmodel: %s (%lld parameters)\n",
                s.weights.empty() ? "paper architecture, random weights" : s.weights.c_str(),
                params.arch.parameter_count());
    const std::vector<Row> rows = model_rows(params, cores, threads, s);
    std::vector<Row> process;
    if (s.process) process = process_rows(cores, threads, s);
    Peak best;
    for (const Row& r : rows) best.merge(r.race_peak);
    for (const Row& r : process) best.merge(r.race_peak);
    std::printf("clock: %s\n",
                s.cpu_clock ? "each run timed by the calling thread's CPU time (all single-threaded)" : "wall clock");
    std::printf(
        "FMA peak on %d threads, measured in every race (best seen): fp32 %.1f GFLOP/s (%s), bf16 %.1f GFLOP/s\n",
        s.cpu_clock ? 1 : cores, best.fp32, fma_instruction(), best.bf16);
    print_rows(rows, best);
    if (s.process) print_process_rows(process, best);
    json doc = {{"clock", s.cpu_clock ? "thread-cpu" : "wall"},
                {"cores", cores},
                {"threads", threads},
                {"isa", isa_name(best_isa())},
                {"cpu_features", cpu_feature_names()},
                {"peak_fp32_gflops", best.fp32},
                {"peak_bf16_gflops", best.bf16},
                {"rows", json::array()},
                {"process_block", json::array()}};
    for (const Row& r : rows) doc["rows"].push_back(r.to_json(best));
    for (const Row& r : process) doc["process_block"].push_back(r.to_json(best));
    if (s.aggregation) doc["aggregation"] = aggregation_rows(s);
    doc["run"] = s.full ? "full" : "default";
    doc["memory"] = {
        {"limit_bytes", s.memory.bytes}, {"limit_source", s.memory.source()}, {"peak_rss_bytes", peak_rss()}};
    doc["skipped"] = json::array();
    for (const Skip& k : skipped) doc["skipped"].push_back(k.to_json());
    std::fprintf(stderr, "pushgn-bench: peak resident set %s; %zu skipped\n", format_bytes(double(peak_rss())).c_str(),
                 skipped.size());
    if (!s.json_path.empty()) {
      std::ofstream f(s.json_path);
      f << doc.dump(2) << "\n";
      if (!f) throw Error(s.json_path + ": cannot write");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
