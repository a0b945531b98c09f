// pushgn datagen: generate simulated pushes with MuJoCo into a .pgnd dataset.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "args.hpp"
#include "commands.hpp"
#include "cone_option.hpp"
#include "datagen/config.hpp"
#include "datagen/generate.hpp"
#include "datagen/merge.hpp"
#include "mpi_world.hpp"
#include "pushgn/types.hpp"

namespace pushgn::cli {

const char* const kDatagenUsage =
    "usage: pushgn datagen --out D --scenes K --seed S [options]\n"
    "\n"
    "Simulates random table-top scenes of boxes (and cylinders) in MuJoCo and records pushes (docs/datagen.md).\n"
    "Same seed and options give the same bytes, whatever the thread count; an interrupted run\n"
    "(Ctrl-C) leaves D.partial, and rerunning the same command resumes it.\n"
    "  --out D              output dataset (.pgnd)\n"
    "  --scenes K           scenes in the whole generation (scene ids 0..K-1)\n"
    "  --seed S             random seed\n"
    "  --threads T          worker threads (default: all cores)\n"
    "  --shard k/K          generate only part k of K (k = 1..K); `pushgn merge` joins the parts\n"
    "  --pushes P           pushes per scene (200)\n"
    "  --objects A-B        boxes per scene, uniform (1-5)\n"
    "  --region X[xY]       box centres uniform in an X by Y m rectangle (1x1)\n"
    "  --size A-B           every box edge length uniform in A..B m (0.05-0.2)\n"
    "  --timestep DT        simulation time step, s (0.002)\n"
    "  --friction MU        sliding friction (0.6)\n"
    "  --density RHO        box density, kg/m^3 (400)\n"
    "  --cone C             friction cones: elliptic (isotropic, the default) or pyramidal\n"
    "                       (MuJoCo's default, direction-dependent; the v1 data)\n"
    "  --off-base F         each box starts on one of its 4 side faces with chance F (default 0:\n"
    "                       upright), for evaluation on boxes lying on another face\n"
    "  --pusher-depth L     pusher extent along the push, m (0.03)\n"
    "  --pusher-width W     pusher extent across the push, m (0.08)\n"
    "  --pusher-height H    m (0.12)\n"
    "  --pusher-clearance C pusher bottom above the table, m (0.005)\n"
    "  --pusher-speed V     m/s (0.2)\n"
    "  --pusher-approach A  start with the front face A m before the target's footprint (0.1)\n"
    "  --rest-linear V      at rest below V m/s (0.001)\n"
    "  --rest-angular W     and below W rad/s (0.01)\n"
    "  --settle-time T      settle at most T s after a push (1)\n"
    "  --dr-friction A:B    domain randomisation: draw per scene from A..B (also --dr-density,\n"
    "                       --dr-pusher-width, --dr-pusher-depth)\n"
    "  --dr-object-friction [log:]A:B  draw each object's friction from A..B, uniform or (log:)\n"
    "                       log-uniform (also --dr-object-density, kg/m^3); writes format version 2\n"
    "  --cylinders F        each object is a cylinder with chance F (default 0: boxes only;\n"
    "                       F > 0 writes format version 2)\n"
    "  --lying F            a cylinder with h >= 2r starts on its side with chance F (0)\n"
    "  --cylinder-radius A-B  cylinder radius, m (0.02-0.06)\n"
    "  --cylinder-height A-B  cylinder height, m (0.05-0.25)\n"
    "  --rolling-friction B rolling friction of cylinders, m (0.005; contact dimension 6)\n"
    "  --torsional-friction S  torsional friction of cylinders, m (0.005)\n"
    "  --resettle-time T    after a push that ended still moving, settle unrecorded up to T s (0)\n"
    "  --no-fast-forward    simulate every step of the pusher's free flight too (slower)\n"
    "  --no-sleep           keep resting objects in the solver too (slower)\n"
    "  --status-every S     print a progress line every S seconds (for logs; the progress bar\n"
    "                       appears only on a terminal)\n";

namespace {

std::atomic<bool> g_interrupted{false};

// Restores the default action of both stop signals (sigaction is async-signal-safe).
extern "C" void default_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

extern "C" void on_signal(int) {
  g_interrupted = true;
  default_stop_signals();  // a second Ctrl-C or SIGTERM, either one, kills at once
}

// Ctrl-C or SIGTERM asks for a clean stop; a second one kills (the partial file stays resumable).
void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);  // one handler at a time: the second signal waits for the reset
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

double positive(const Args& args, const std::string& name, double fallback) {
  const double v = args.number(name, fallback);
  if (!(v > 0)) throw UsageError{"--" + name + " must be positive"};
  return v;
}

double non_negative(const Args& args, const std::string& name, double fallback) {
  const double v = args.number(name, fallback);
  if (!(v >= 0)) throw UsageError{"--" + name + " must not be negative"};
  return v;
}

// "A-B", "A:B" or "A".
datagen::Range parse_range(const std::string& name, const std::string& text) {
  std::size_t sep = text.find(':');
  if (sep == std::string::npos) sep = text.find('-', 1);
  const std::string lo = text.substr(0, sep), hi = sep == std::string::npos ? lo : text.substr(sep + 1);
  try {
    std::size_t used_lo = 0, used_hi = 0;
    const datagen::Range r{std::stod(lo, &used_lo), std::stod(hi, &used_hi)};
    if (used_lo != lo.size() || used_hi != hi.size() || !(r.lo <= r.hi)) throw std::invalid_argument("range");
    return r;
  } catch (const std::exception&) {
    throw UsageError{"--" + name + " expects a range A-B (A <= B), got '" + text + "'"};
  }
}

std::optional<datagen::Range> optional_range(const Args& args, const std::string& name) {
  if (!args.has(name)) return std::nullopt;
  const datagen::Range r = parse_range(name, args.get(name, ""));
  if (!(r.lo > 0)) throw UsageError{"--" + name + " must be positive"};
  return r;
}

// A per-object law "[log:]A:B" (log: log-uniform), or nullopt without the option.
std::optional<datagen::ObjectLaw> optional_law(const Args& args, const std::string& name) {
  if (!args.has(name)) return std::nullopt;
  std::string text = args.get(name, "");
  datagen::ObjectLaw law;
  if (text.rfind("log:", 0) == 0) {
    law.log_uniform = true;
    text = text.substr(4);
  }
  law.range = parse_range(name, text);
  if (!(law.range.lo > 0)) throw UsageError{"--" + name + " must be positive"};
  return law;
}

// A fraction in [0, 1], or `fallback` without the option.
double fraction(const Args& args, const std::string& name, double fallback) {
  if (!args.has(name)) return fallback;
  const double v = args.number(name, fallback);
  if (!(v >= 0 && v <= 1)) throw UsageError{"--" + name + " must be in [0, 1]"};
  return v;
}

datagen::Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("shard");
    std::size_t used_k = 0, used_n = 0;
    const long long k = std::stoll(text.substr(0, slash), &used_k), n = std::stoll(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1 || n < 1 || k < 1 || k > n)
      throw std::invalid_argument("shard");
    return {static_cast<std::uint64_t>(k - 1), static_cast<std::uint64_t>(n)};
  } catch (const std::exception&) {
    throw UsageError{"--shard expects k/K with 1 <= k <= K, got '" + text + "'"};
  }
}

std::string duration_text(double seconds) {
  const long long s = static_cast<long long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, s / 60 % 60);
  else
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  return buf;
}

void print_progress(const datagen::Progress& p, bool bar) {
  const double rate = p.seconds > 0 ? static_cast<double>(p.pushes_new) / p.seconds : 0.0;
  const double left = rate > 0 ? static_cast<double>(p.pushes_total - p.pushes_done) / rate : 0.0;
  const double share = p.pushes_total ? static_cast<double>(p.pushes_done) / static_cast<double>(p.pushes_total) : 1.0;
  if (bar) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(share * kWidth);
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  %llu/%llu pushes  %.0f pushes/s  ETA %s   ",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(), 100.0 * share,
                 static_cast<unsigned long long>(p.pushes_done), static_cast<unsigned long long>(p.pushes_total), rate,
                 duration_text(left).c_str());
  } else {
    std::fprintf(stderr, "progress: %llu/%llu pushes (%.1f%%), %.0f pushes/s, elapsed %s, ETA %s\n",
                 static_cast<unsigned long long>(p.pushes_done), static_cast<unsigned long long>(p.pushes_total),
                 100.0 * share, rate, duration_text(p.seconds).c_str(), duration_text(left).c_str());
  }
  std::fflush(stderr);
}

// Rank k's part of an MPI generation: `out`.part-(k+1)-of-N, resumable like any shard.
std::string mpi_part_path(const std::string& out, const MpiWorld& world) {
  return out + ".part-" + std::to_string(world.rank + 1) + "-of-" + std::to_string(world.size);
}

// Every rank generates its part; when all are complete, rank 0 merges them into `out` and removes
// them. A rank's error stops the whole job (no rank waits for it); an interruption leaves every
// part resumable by the same command with the same rank count.
int run_datagen_ranks(const datagen::GeneratorConfig& c, const std::string& out, const std::string& part,
                      const datagen::RunOptions& options, const MpiWorld& world, bool bar) {
  datagen::RunResult r;
  try {
    r = datagen::generate_dataset(c, part, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn datagen: rank %d of %d: %s\n", world.rank, world.size, e.what());
    mpi_abort(1);
  }
  if (bar) std::fputc('\n', stderr);
  if (!mpi_all_ok(r.complete)) {
    if (world.rank == 0) {
      std::fprintf(stderr,
                   "pushgn datagen: interrupted: the parts %s.part-*-of-%d hold what is done; rerun the same command "
                   "with %d ranks to resume\n",
                   out.c_str(), world.size, world.size);
    }
    return 130;
  }
  if (world.rank == 0) {
    std::vector<std::string> parts;
    for (int k = 0; k < world.size; ++k) parts.push_back(mpi_part_path(out, {k, world.size}));
    const datagen::MergeReport m = datagen::merge_shards(parts, out);
    for (const std::string& p : parts) std::filesystem::remove(p);
    std::printf("wrote %s: %llu scenes, %llu pushes from %d ranks; rank 0: %llu new pushes in %.1f s with %d threads\n",
                out.c_str(), static_cast<unsigned long long>(m.scenes), static_cast<unsigned long long>(m.pushes),
                world.size, static_cast<unsigned long long>(r.pushes_new), r.seconds, options.threads);
  }
  return mpi_all_ok(true) ? 0 : 1;
}

}  // namespace

int run_datagen(const std::vector<std::string>& argv) {
  const Args args(argv, {{"out", true},
                         {"scenes", true},
                         {"seed", true},
                         {"threads", true},
                         {"shard", true},
                         {"pushes", true},
                         {"objects", true},
                         {"region", true},
                         {"size", true},
                         {"timestep", true},
                         {"friction", true},
                         {"density", true},
                         {"pusher-depth", true},
                         {"pusher-width", true},
                         {"pusher-height", true},
                         {"pusher-clearance", true},
                         {"pusher-speed", true},
                         {"pusher-approach", true},
                         {"rest-linear", true},
                         {"rest-angular", true},
                         {"settle-time", true},
                         {"dr-friction", true},
                         {"dr-density", true},
                         {"dr-pusher-width", true},
                         {"dr-pusher-depth", true},
                         {"no-fast-forward", false},
                         {"no-sleep", false},
                         {"cone", true},
                         {"status-every", true},
                         {"off-base", true},
                         {"dr-object-friction", true},
                         {"dr-object-density", true},
                         {"cylinders", true},
                         {"lying", true},
                         {"cylinder-radius", true},
                         {"cylinder-height", true},
                         {"rolling-friction", true},
                         {"torsional-friction", true},
                         {"resettle-time", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  datagen::GeneratorConfig c;
  const std::string out = args.required("out");
  const long long scenes = args.integer("scenes", -1), seed = args.integer("seed", -1);
  if (!args.has("scenes")) throw UsageError{"missing required option --scenes"};
  if (!args.has("seed")) throw UsageError{"missing required option --seed"};
  if (scenes < 1) throw UsageError{"--scenes must be at least 1"};
  if (seed < 0) throw UsageError{"--seed must not be negative"};
  c.scenes = static_cast<std::uint64_t>(scenes);
  c.seed = static_cast<std::uint64_t>(seed);
  const long long pushes = args.integer("pushes", 200);
  if (pushes < 1 || pushes > 1000000) throw UsageError{"--pushes must be in 1..1000000"};
  c.scene.pushes = static_cast<int>(pushes);
  if (args.has("objects")) {
    const datagen::Range r = parse_range("objects", args.get("objects", ""));
    if (r.lo != static_cast<int>(r.lo) || r.hi != static_cast<int>(r.hi) || r.lo < 1 || r.hi > 64) {
      throw UsageError{"--objects expects whole numbers A-B with 1 <= A <= B <= 64"};
    }
    c.scene.min_objects = static_cast<int>(r.lo);
    c.scene.max_objects = static_cast<int>(r.hi);
  }
  if (args.has("region")) {
    const std::string text = args.get("region", "");
    const std::size_t x = text.find('x');
    try {
      std::size_t used = 0;
      c.scene.region_x = std::stod(text.substr(0, x), &used);
      if (used != (x == std::string::npos ? text.size() : x)) throw std::invalid_argument("region");
      c.scene.region_y = x == std::string::npos ? c.scene.region_x : std::stod(text.substr(x + 1), &used);
      if (x != std::string::npos && used != text.size() - x - 1) throw std::invalid_argument("region");
    } catch (const std::exception&) {
      throw UsageError{"--region expects X or XxY in metres, got '" + text + "'"};
    }
    if (!(c.scene.region_x > 0 && c.scene.region_y > 0)) throw UsageError{"--region must be positive"};
  }
  if (args.has("size")) {
    c.scene.size = parse_range("size", args.get("size", ""));
    if (!(c.scene.size.lo > 0)) throw UsageError{"--size must be positive"};
  }
  c.physics.timestep = positive(args, "timestep", c.physics.timestep);
  c.physics.friction = positive(args, "friction", c.physics.friction);
  c.physics.density = positive(args, "density", c.physics.density);
  c.pusher.depth = positive(args, "pusher-depth", c.pusher.depth);
  c.pusher.width = positive(args, "pusher-width", c.pusher.width);
  c.pusher.height = positive(args, "pusher-height", c.pusher.height);
  c.pusher.clearance = non_negative(args, "pusher-clearance", c.pusher.clearance);
  c.pusher.speed = positive(args, "pusher-speed", c.pusher.speed);
  c.pusher.approach = non_negative(args, "pusher-approach", c.pusher.approach);
  c.settle.rest_linear = positive(args, "rest-linear", c.settle.rest_linear);
  c.settle.rest_angular = positive(args, "rest-angular", c.settle.rest_angular);
  c.settle.max_time = positive(args, "settle-time", c.settle.max_time);
  c.randomization.friction = optional_range(args, "dr-friction");
  c.randomization.density = optional_range(args, "dr-density");
  c.randomization.pusher_width = optional_range(args, "dr-pusher-width");
  c.randomization.pusher_depth = optional_range(args, "dr-pusher-depth");
  if (args.has("off-base")) {
    c.scene.off_base = args.number("off-base", 0);
    if (!(c.scene.off_base >= 0 && c.scene.off_base <= 1)) throw UsageError{"--off-base must be in [0, 1]"};
  }
  if (args.has("cone")) c.physics.elliptic_cones = parse_cone_option(args.get("cone", ""));
  c.randomization.object_friction = optional_law(args, "dr-object-friction");
  c.randomization.object_density = optional_law(args, "dr-object-density");
  if (c.randomization.object_friction && c.randomization.friction)
    throw UsageError{"--dr-object-friction and --dr-friction: friction is drawn per object or per scene, not both"};
  if (c.randomization.object_density && c.randomization.density)
    throw UsageError{"--dr-object-density and --dr-density: density is drawn per object or per scene, not both"};
  c.scene.cylinders = fraction(args, "cylinders", c.scene.cylinders);
  c.scene.lying = fraction(args, "lying", c.scene.lying);
  if (args.has("cylinder-radius"))
    c.scene.cylinder_radius = parse_range("cylinder-radius", args.get("cylinder-radius", ""));
  if (args.has("cylinder-height"))
    c.scene.cylinder_height = parse_range("cylinder-height", args.get("cylinder-height", ""));
  c.physics.rolling = non_negative(args, "rolling-friction", c.physics.rolling);
  c.physics.torsional = non_negative(args, "torsional-friction", c.physics.torsional);
  c.settle.resettle_time = non_negative(args, "resettle-time", c.settle.resettle_time);
  c.shortcuts.fast_forward = !args.has("no-fast-forward");
  c.shortcuts.sleep = !args.has("no-sleep");
  datagen::validate(c);

  datagen::RunOptions options;
  const long long threads = args.integer("threads", std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1 || threads > 1024) throw UsageError{"--threads must be in 1..1024"};
  options.threads = static_cast<int>(threads);
  if (args.has("shard")) options.shard = parse_shard(args.get("shard", ""));
  // Under MPI (docs/cluster.md) rank k generates part k + 1 of N, then rank 0 merges the parts
  // into `out`: the bytes of the single-process run, whatever N and the threads per rank.
  const MpiWorld world = mpi_world();
  std::string target = out;
  if (world.active()) {
    if (args.has("shard")) throw UsageError{"--shard and MPI ranks both split the scenes: use one of them"};
    if (std::filesystem::exists(out)) throw pushgn::Error(out + ": exists");  // every rank sees it and stops
    options.shard = {static_cast<std::uint64_t>(world.rank), static_cast<std::uint64_t>(world.size)};
    target = mpi_part_path(out, world);
  }
  const bool bar = world.rank == 0 && isatty(STDERR_FILENO) != 0;
  const double status_every = args.has("status-every") ? positive(args, "status-every", 60) : 0.0;
  if (bar) {
    options.progress_interval = 0.25;
    options.on_progress = [](const datagen::Progress& p) { print_progress(p, true); };
  } else if (status_every > 0 && world.rank == 0) {
    options.progress_interval = status_every;
    options.on_progress = [](const datagen::Progress& p) { print_progress(p, false); };
  }
  install_stop_handlers();
  options.stop = [] { return g_interrupted.load(); };

  if (world.active()) return run_datagen_ranks(c, out, target, options, world, bar);
  const datagen::RunResult r = datagen::generate_dataset(c, out, options);
  if (bar) std::fputc('\n', stderr);
  const double rate = r.seconds > 0 ? static_cast<double>(r.pushes_new) / r.seconds : 0.0;
  if (!r.complete) {
    std::fprintf(
        stderr,
        "pushgn datagen: interrupted: %s holds %llu complete scenes (%llu pushes); rerun the same command to resume\n",
        r.partial_path.c_str(), static_cast<unsigned long long>(r.scenes_written),
        static_cast<unsigned long long>(r.pushes_written));
    return 130;
  }
  if (r.scenes_redrawn) {
    std::fprintf(stderr, "note: %llu scenes failed to simulate and were redrawn from their next random stream\n",
                 static_cast<unsigned long long>(r.scenes_redrawn));
  }
  std::printf(
      "wrote %s: %llu scenes, %llu pushes (%llu resumed scenes); %llu new pushes in %.1f s = %.1f pushes/s with %d "
      "threads\n",
      out.c_str(), static_cast<unsigned long long>(r.scenes_written), static_cast<unsigned long long>(r.pushes_written),
      static_cast<unsigned long long>(r.scenes_resumed), static_cast<unsigned long long>(r.pushes_new), r.seconds, rate,
      options.threads);
  return 0;
}

}  // namespace pushgn::cli
