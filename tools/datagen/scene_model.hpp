// The MuJoCo model of one scene, compiled from MJCF text built in memory.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/scene_physics.hpp"
#include "pushgn/types.hpp"

namespace pushgn::datagen {

// Collision bits: the table has 1, the pusher 2, boxes both, so boxes touch everything and the
// pusher (above the table) never produces pusher-table contacts.
inline constexpr int kTableBits = 1, kPusherBits = 2, kBoxBits = 3;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

// The MJCF geom attributes of an object's shape: its type and size (MuJoCo's half sizes; a cylinder's
// radius and half height) and, for a cylinder, contact dimension 6 (rolling and torsional friction).
std::string mjcf_geom_shape(const Object& object);

// MJCF for a table plane, one free body per object (bodies 1..n, geoms 1..n; their shapes and
// sizes, not their poses, which the simulator sets), the mocap pusher
// (body n+1, geom n+1), which collides with the boxes but not with the table, and the static
// `fixtures` (boxes at their poses, geoms n+2.. of one body welded to the world), which the
// boxes collide with. MuJoCo makes no contacts between the pusher and the fixtures (both are
// welded to the world), so whether the pusher meets one is a question of geometry.
std::string scene_mjcf(const std::vector<Object>& objects, const ScenePhysics& physics,
                       const std::vector<Object>& fixtures = {});

// Compiles MJCF text; throws Error with MuJoCo's message on failure.
ModelPtr compile_mjcf(const std::string& xml);

}  // namespace pushgn::datagen
