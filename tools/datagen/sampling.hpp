// The paper's scene and push distribution: initial boxes, per-scene physics, and push plans.
#pragma once

#include <cstdint>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/random.hpp"
#include "datagen/scene_physics.hpp"
#include "pushgn/types.hpp"

namespace pushgn::datagen {

// A push to execute: the recorded push (direction d, endpoint e = the pusher centre at the end),
// its target, and where the pusher's centre starts.
struct PlannedPush {
  Push push;
  std::uint32_t target = 0;
  Vec3 start{};
};

// The scene's physics: the fixed values, or draws from the randomisation ranges.
ScenePhysics draw_physics(const GeneratorConfig& config, Rng& rng);

// Objects resting on the table, centres uniform in the region, yaw uniform, no two footprints
// overlapping (rejection sampling). Boxes: every edge length uniform; upright, or with chance
// scene.off_base on one of their 4 side faces. Cylinders (chance scene.cylinders): radius and height
// uniform; standing, or with chance scene.lying on their side when h >= 2r. Throws Error if the
// objects cannot be placed.
std::vector<Object> sample_objects(const SceneParams& scene, Rng& rng);

// A push on the current scene: a target chosen uniformly, an endpoint uniform in its footprint at rest
// (docs/datagen.md), a uniform horizontal direction; the pusher starts with its front face
// pusher.approach before the target's footprint. Start poses overlapping an object are redrawn.
PlannedPush plan_push(const std::vector<Object>& objects, const PusherParams& pusher, Rng& rng);

}  // namespace pushgn::datagen
