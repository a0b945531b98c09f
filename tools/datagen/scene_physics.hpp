// The physics of one scene after domain randomisation: what a generation drew for it, and what
// the MuJoCo model (scene_model.hpp) is built from. No MuJoCo here, so that readers of recorded
// data (evaluation, Python) can reconstruct it without the simulator.
#pragma once

#include <vector>

#include "datagen/config.hpp"

namespace pushgn::datagen {

// The physical parameters of one scene after domain randomisation.
struct ScenePhysics {
  double timestep = 0;
  double friction = 0;
  double density = 0;
  bool elliptic_cones = false;
  PusherParams pusher;
  // Per-object material (docs/datagen.md, "Cylinders, per-object material, rolling and settling"):
  // friction and density of each object in object order, or both empty when every object has the
  // scene's. When set, every object geom carries its own friction triple (sliding, torsional,
  // rolling) and contact priority 1, so that it governs its table and pusher contacts.
  std::vector<double> object_friction, object_density;
  double torsional = 0, rolling = 0;  // m, of every object geom when per-object material is set
};

}  // namespace pushgn::datagen
