// pushgn-bench-physics: wall time per push in MuJoCo, single thread, no rendering, for scenes of
// 1..5 boxes under the generator's settings, with its shortcuts (fast-forward, sleep) and with every step.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/scene_generator.hpp"

namespace {

using pushgn::datagen::GeneratorConfig;

struct Timing {
  double ms_per_push = 0;      // wall time
  double cpu_ms_per_push = 0;  // this thread's CPU time: what the wall time would be on an idle core
  double steps_per_push = 0;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Generates `scenes` scenes of exactly `objects` boxes and times them as a whole (model
// compilation and the initial settling included, as in the generator).
Timing time_scenes(int objects, int scenes, int pushes, bool shortcuts, std::uint64_t seed) {
  GeneratorConfig c;
  c.seed = seed;
  c.scene.min_objects = c.scene.max_objects = objects;
  c.scene.pushes = pushes;
  c.shortcuts.fast_forward = c.shortcuts.sleep = shortcuts;
  double steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  for (int s = 0; s < scenes; ++s) {
    for (const auto& sample : pushgn::datagen::generate_scene(c, static_cast<std::uint64_t>(s)).samples)
      steps += sample.info.steps;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = thread_cpu_seconds() - cpu0;
  const double total = static_cast<double>(scenes) * pushes;
  return {1000.0 * seconds / total, 1000.0 * cpu / total, steps / total};
}

int usage(int code) {
  std::fputs(
      "usage: pushgn-bench-physics [--scenes N] [--pushes P] [--seed S] [--json]\n"
      "Times MuJoCo pushes (single thread) for scenes of 1..5 boxes: N scenes (default 3) of P pushes\n"
      "(default 200) per object count, each run twice: with the generator's shortcuts (fast-forward\n"
      "and sleep) and with every step simulated. --json prints the figures as JSON.\n",
      code == 0 ? stdout : stderr);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 3, pushes = 200;
  std::uint64_t seed = 12345;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> long long {
      if (i + 1 >= argc) std::exit(usage(2));
      return std::atoll(argv[++i]);
    };
    if (a == "--scenes")
      scenes = static_cast<int>(value());
    else if (a == "--pushes")
      pushes = static_cast<int>(value());
    else if (a == "--seed")
      seed = static_cast<std::uint64_t>(value());
    else if (a == "--json")
      json = true;
    else if (a == "--help" || a == "-h")
      return usage(0);
    else
      return usage(2);
  }
  if (scenes < 1 || pushes < 1) return usage(2);

  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf("MuJoCo wall time per push, single thread, %d scenes x %d pushes per row\n", scenes, pushes);
    std::printf("%-8s | %9s %9s %7s | %9s %9s %7s | %6s\n", "objects", "wall ms", "cpu ms", "steps", "wall ms",
                "cpu ms", "steps", "ratio");
    std::printf("%-8s | %-27s | %-27s | %6s\n", "", "generator (shortcuts on)", "every step simulated", "(cpu)");
  }
  for (int n = 1; n <= 5; ++n) {
    const Timing fast = time_scenes(n, scenes, pushes, true, seed);
    const Timing full = time_scenes(n, scenes, pushes, false, seed);
    rows.push_back({{"objects", n},
                    {"generator_ms_per_push", fast.ms_per_push},
                    {"generator_cpu_ms_per_push", fast.cpu_ms_per_push},
                    {"generator_steps_per_push", fast.steps_per_push},
                    {"every_step_ms_per_push", full.ms_per_push},
                    {"every_step_cpu_ms_per_push", full.cpu_ms_per_push},
                    {"every_step_steps_per_push", full.steps_per_push}});
    if (!json) {
      std::printf("%-8d | %9.3f %9.3f %7.1f | %9.3f %9.3f %7.1f | %5.2fx\n", n, fast.ms_per_push, fast.cpu_ms_per_push,
                  fast.steps_per_push, full.ms_per_push, full.cpu_ms_per_push, full.steps_per_push,
                  full.cpu_ms_per_push / fast.cpu_ms_per_push);
      std::fflush(stdout);
    }
  }
  if (json) {
    std::printf("%s\n",
                nlohmann::json(
                    {{"benchmark", "physics"}, {"scenes", scenes}, {"pushes", pushes}, {"seed", seed}, {"rows", rows}})
                    .dump(2)
                    .c_str());
  }
  return 0;
}
