// Draw order per scene: physics (if randomised), boxes, then per push its plan.
#include "scene_generator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "motion.hpp"
#include "push_simulator.hpp"
#include "random.hpp"
#include "sampling.hpp"

namespace pushgn::datagen {

namespace {

std::vector<data::Sample> simulate_scene(const GeneratorConfig& config, std::uint64_t scene, int attempt,
                                         const std::function<bool()>& stop) {
  Rng rng(config.seed, scene, static_cast<std::uint64_t>(attempt));
  const ScenePhysics physics = draw_physics(config, rng);
  PushSimulator sim(sample_boxes(config.scene, rng), physics, config.settle, config.shortcuts);
  sim.settle();
  std::vector<data::Sample> samples(static_cast<std::size_t>(config.scene.pushes));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (stop && stop()) return {};
    data::Sample& s = samples[i];
    sim.read_objects(s.record.before.objects);
    const PlannedPush plan = plan_push(s.record.before.objects, physics.pusher, rng);
    const PushOutcome outcome = sim.push(plan.start, plan.push.endpoint, plan.target);
    sim.read_objects(s.record.after.objects);
    s.record.push = plan.push;
    s.record.scene_id = static_cast<long long>(scene);
    s.info = {scene,         static_cast<std::uint32_t>(i), plan.target,
              outcome.steps, outcome.target_touched,        data::any_tipped(s.record)};
  }
  return samples;
}

}  // namespace

ScenePhysics scene_physics(const GeneratorConfig& config, std::uint64_t scene, int attempt) {
  Rng rng(config.seed, scene, static_cast<std::uint64_t>(attempt));
  return draw_physics(config, rng);  // the first draws of a scene's stream (see simulate_scene)
}

ScenePhysics recorded_scene_physics(const GeneratorConfig& config, std::uint64_t scene,
                                    const std::vector<Object>& objects) {
  for (int attempt = 0; attempt < kSceneAttempts; ++attempt) {
    Rng rng(config.seed, scene, static_cast<std::uint64_t>(attempt));
    const ScenePhysics physics = draw_physics(config, rng);
    std::vector<Object> boxes;
    try {
      boxes = sample_boxes(config.scene, rng);
    } catch (const Error&) {
      continue;  // this stream's boxes did not fit: the generator went on to the next one too
    }
    bool same = boxes.size() == objects.size();
    for (std::size_t i = 0; same && i < boxes.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        // The dataset stores sizes as float32.
        same = same && std::abs(boxes[i].size[k] - objects[i].size[k]) <= 1e-6 * std::max(1.0, boxes[i].size[k]);
      }
    }
    if (same) return physics;
  }
  throw Error("scene " + std::to_string(scene) + ": its boxes are none of the generator's draws for this scene (" +
              std::to_string(kSceneAttempts) + " random streams tried): data from other settings than its metadata");
}

SceneResult generate_scene(const GeneratorConfig& config, std::uint64_t scene, const std::function<bool()>& stop) {
  for (int attempt = 0;; ++attempt) {
    try {
      return {simulate_scene(config, scene, attempt, stop), attempt};
    } catch (const Error& e) {
      if (attempt + 1 == kSceneAttempts) {
        throw Error("scene " + std::to_string(scene) + ": " + e.what() + " (in all " + std::to_string(kSceneAttempts) +
                    " attempts)");
      }
    }
  }
}

}  // namespace pushgn::datagen
