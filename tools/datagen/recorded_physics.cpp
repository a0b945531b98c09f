// Scene physics from the generator's random streams (recorded_physics.hpp).
#include "datagen/recorded_physics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "datagen/random.hpp"
#include "datagen/sampling.hpp"

namespace pushgn::datagen {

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
      boxes = sample_objects(config.scene, rng);  // per-object material is recorded in version 2 files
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

}  // namespace pushgn::datagen
