// One scene from its seed: sample, settle, and record its pushes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/recorded_physics.hpp"
#include "datagen/scene_model.hpp"
#include "dataset/dataset.hpp"

namespace pushgn::datagen {

struct SceneResult {
  std::vector<data::Sample> samples;  // empty if stopped
  int attempt = 0;                    // the random stream used: 0 unless the scene was redrawn
};

// The config.scene.pushes samples of scene `scene`, a function of (config, scene) alone. Stops
// early (no samples) if `stop` turns true between pushes; throws Error after kSceneAttempts failures.
SceneResult generate_scene(const GeneratorConfig& config, std::uint64_t scene, const std::function<bool()>& stop = {});

}  // namespace pushgn::datagen
