// pushgn-bench-bullet: how a model trained on MuJoCo predicts pushes simulated by another engine.
//
// Re-simulates N recorded pushes of a dataset in Bullet 3.24 (bullet_push.hpp: the generator's push
// procedure, each scene's own physics re-derived from the metadata) and scores, against Bullet's
// outcomes, the model's predictions and MuJoCo's recorded outcomes (MuJoCo used as a predictor of
// Bullet): issue 11's "robustness to the simulator itself". The model's usual error against
// MuJoCo on the same pushes is printed beside them.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bullet_push.hpp"
#include "datagen/scene_generator.hpp"
#include "pushgn/pushgn.hpp"
#include "trainer/accuracy.hpp"
#include "trainer/push_source.hpp"
#include "trainer/scene_pushers.hpp"

namespace {

using namespace pushgn;

int usage(int code) {
  std::fputs(
      "usage: pushgn-bench-bullet --weights W.pgnw --data D [--split S] [--pushes N] [--mirror-average]\n"
      "                           [--json]\n"
      "Re-simulates N pushes of D (default 300, spread evenly over split S, default test) in Bullet\n"
      "with the physics D's metadata records (per-scene draws re-derived), then prints three Table III\n"
      "rows over the same pushes: the model against Bullet's outcomes, MuJoCo's recorded outcomes\n"
      "against Bullet's (MuJoCo as a predictor of Bullet), and the model against MuJoCo's. Each with\n"
      "its no-change baseline and relative error (docs/accuracy.md, \"Another simulator\").\n",
      code == 0 ? stdout : stderr);
  return code;
}

void print_row(const char* name, const eval::AccuracyTable& t) {
  const eval::ErrorGroup& a = t.all();
  std::printf("%-28s %9.4f cm %9.4f deg | %9.4f cm %9.4f deg | %6.1f %% %6.1f %%\n", name, a.position_cm.mean(),
              a.orientation_deg.mean(), a.baseline_position_cm.mean(), a.baseline_orientation_deg.mean(),
              100 * a.position_cm.mean() / a.baseline_position_cm.mean(),
              100 * a.orientation_deg.mean() / a.baseline_orientation_deg.mean());
}

}  // namespace

int main(int argc, char** argv) {
  std::string weights, data, split = "test";
  long long pushes = 300;
  bool json = false, mirror = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) std::exit(usage(2));
      return argv[++i];
    };
    if (a == "--weights") {
      weights = value();
    } else if (a == "--data") {
      data = value();
    } else if (a == "--split") {
      split = value();
    } else if (a == "--pushes") {
      const std::string v = value();
      char* end = nullptr;
      pushes = std::strtoll(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || pushes < 1 || pushes > 100000000) {
        std::fprintf(stderr, "pushgn-bench-bullet: --pushes must be an integer in 1..100000000, not '%s'\n", v.c_str());
        return 2;
      }
    } else if (a == "--mirror-average") {
      mirror = true;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--help" || a == "-h") {
      return usage(0);
    } else {
      std::fprintf(stderr, "pushgn-bench-bullet: unknown option '%s'\n", a.c_str());
      return usage(2);
    }
  }
  if (weights.empty() || data.empty()) return usage(2);
  try {
    const Model model = Model::load(weights);
    PredictorOptions options;
    options.mirror_average = mirror;
    Predictor predictor(model, options);
    eval::SpreadPushes source(data, eval::parse_split_option(split), pushes);
    pushes = source.size();
    const datagen::GeneratorConfig config = datagen::config_from_metadata(source.metadata_json());
    std::optional<eval::ScenePushers> pushers;  // a model with pusher inputs gets each scene's own
    if (model.architecture().pusher_inputs) pushers.emplace(source.metadata_json(), data);
    eval::AccuracyTable model_vs_bullet, mujoco_vs_bullet, model_vs_mujoco;
    long long done = 0;
    std::vector<Scene> predicted;
    const bool counter = !json && isatty(STDERR_FILENO);  // a bar on a terminal, not lines in a log
    for (PushRecord record; source.next(record);) {
      ++done;
      if (counter) std::fprintf(stderr, "\r%lld/%lld pushes", done, pushes);
      if (record.scene_id < 0) throw Error(data + ": a record without a scene id (its physics is unknown)");
      const datagen::ScenePhysics physics =
          datagen::recorded_scene_physics(config, static_cast<std::uint64_t>(record.scene_id), record.before.objects);
      const Scene bullet = bench::bullet_push(record.before, record.push, physics, config.settle);
      const Scene before[1] = {record.before};
      const Push push[1] = {record.push};
      std::vector<Pusher> pusher;
      if (pushers) pusher.push_back(pushers->of(record));
      predictor.predict(before, push, pusher, predicted);
      model_vs_bullet.add(record.before, bullet, predicted[0]);
      mujoco_vs_bullet.add(record.before, bullet, record.after);
      model_vs_mujoco.add(record.before, record.after, predicted[0]);
    }
    if (counter) std::fprintf(stderr, "\n");
    if (json) {
      const nlohmann::json out = {{"weights", weights},
                                  {"data", data},
                                  {"split", split},
                                  {"pushes", done},
                                  {"mirror_average", mirror},
                                  {"model_vs_bullet", model_vs_bullet.to_json()},
                                  {"mujoco_vs_bullet", mujoco_vs_bullet.to_json()},
                                  {"model_vs_mujoco", model_vs_mujoco.to_json()}};
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    std::printf("%lld pushes of %s (%s split), weights %s%s\n", done, data.c_str(), split.c_str(), weights.c_str(),
                mirror ? ", mirror-averaged" : "");
    std::printf("%-28s %27s | %27s | %17s\n", "all objects", "mean error", "no change (true change)", "relative error");
    print_row("model vs Bullet", model_vs_bullet);
    print_row("MuJoCo (recorded) vs Bullet", mujoco_vs_bullet);
    print_row("model vs MuJoCo (recorded)", model_vs_mujoco);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn-bench-bullet: %s\n", e.what());
    return 1;
  }
}
