// One scene from its seed: sample, settle, and record its pushes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "config.hpp"
#include "dataset.hpp"
#include "scene_model.hpp"

namespace pushgn::datagen {

// How often a scene whose simulation fails (MuJoCo instability, no collision-free push) is
// redrawn from the next random stream before the generation gives up.
inline constexpr int kSceneAttempts = 3;

struct SceneResult {
  std::vector<data::Sample> samples;  // empty if stopped
  int attempt = 0;                    // the random stream used: 0 unless the scene was redrawn
};

// The config.scene.pushes samples of scene `scene`, a function of (config, scene) alone. Stops
// early (no samples) if `stop` turns true between pushes; throws Error after kSceneAttempts failures.
SceneResult generate_scene(const GeneratorConfig& config, std::uint64_t scene, const std::function<bool()>& stop = {});

// The physics scene `scene` was simulated with: the fixed values, or its per-scene draws from the
// randomisation ranges (they are not stored; they follow from seed, scene and `attempt`).
ScenePhysics scene_physics(const GeneratorConfig& config, std::uint64_t scene, int attempt = 0);

// The physics a recorded scene was simulated with: the random stream (attempt) is found by
// redrawing the scene's boxes and matching their count and sizes with `objects` (any recorded
// state of the scene: pushes move boxes but never resize them). Throws Error naming the scene
// when no attempt matches (data from other settings). Cheap: no simulation.
ScenePhysics recorded_scene_physics(const GeneratorConfig& config, std::uint64_t scene,
                                    const std::vector<Object>& objects);

}  // namespace pushgn::datagen
