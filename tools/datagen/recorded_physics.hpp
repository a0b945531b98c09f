// The physics a recorded scene was simulated with, from the generator's settings alone: its
// per-scene draws follow from seed, scene and attempt, and are not stored. No MuJoCo: readers of
// version-1 data (evaluation, Python) call it for the pusher each record was pushed with.
#pragma once

#include <cstdint>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/scene_physics.hpp"
#include "pushgn/types.hpp"

namespace pushgn::datagen {

// How often a scene whose simulation fails (MuJoCo instability, no collision-free push) is
// redrawn from the next random stream before the generation gives up.
inline constexpr int kSceneAttempts = 3;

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
