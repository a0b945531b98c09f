// One push simulated by Bullet 3.24 instead of MuJoCo, to the generator's push procedure
// (docs/datagen.md): the check of how much of the model's error is MuJoCo's own (issue 11,
// "robustness to the simulator"). Built only where Debian's libbullet-dev is installed; never
// linked by the runtime.
#pragma once

#include "datagen/config.hpp"
#include "datagen/scene_model.hpp"
#include "pushgn/types.hpp"

namespace pushgn::bench {

// Simulates `push` on `scene` with Bullet: the boxes settle (as MujocoOutcomeModel::simulate
// does), the pusher (a kinematic box of physics.pusher's size, its bottom pusher.clearance above
// the table, never touching it) moves at pusher.speed from push_start() to the endpoint in
// physics.timestep steps and is removed, and the boxes settle again under `settle`'s rest
// rule. Friction physics.friction on every pair of bodies (each body sqrt of it: Bullet
// multiplies the two), no restitution, rolling or spinning friction, no sleeping; box masses from
// physics.density. Returns the scene after (names kept). Deterministic.
Scene bullet_push(const Scene& scene, const Push& push, const datagen::ScenePhysics& physics,
                  const datagen::SettleParams& settle);

}  // namespace pushgn::bench
