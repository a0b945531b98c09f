// The canonical metadata of a generation (metadata.hpp): with the MuJoCo version it runs on, which
// is why it lives in the simulating library and config_from_metadata (config.cpp) does not.
#include "datagen/metadata.hpp"

#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>

#include "datagen/cylinder_contacts.hpp"
#include "pushgn/version.hpp"

namespace pushgn::datagen {

using nlohmann::json;

namespace {

json range_json(const Range& r) { return json::array({r.lo, r.hi}); }

json optional_range(const std::optional<Range>& r) { return r ? range_json(*r) : json(nullptr); }

json law_json(const ObjectLaw& law) {
  return {{"range", range_json(law.range)}, {"law", law.log_uniform ? "log-uniform" : "uniform"}};
}

}  // namespace

std::string metadata_json(const GeneratorConfig& c, const Shard& shard) {
  json j = {
      {"generator",
       {{"name", "pushgn datagen"},
        {"version", kVersion},
        {"revision", kGeneratorRevision},
        {"mujoco", mj_versionString()}}},
      {"seed", c.seed},
      {"scenes", c.scenes},
      {"pushes_per_scene", c.scene.pushes},
      {"scene",
       {{"objects", json::array({c.scene.min_objects, c.scene.max_objects})},
        {"region", json::array({c.scene.region_x, c.scene.region_y})},
        {"size", range_json(c.scene.size)}}},
      {"physics",
       {{"timestep", c.physics.timestep},
        {"friction", c.physics.friction},
        {"density", c.physics.density},
        {"cone", c.physics.elliptic_cones ? "elliptic" : "pyramidal"},
        {"solver", "MuJoCo defaults (Newton, Euler integrator)"}}},
      {"pusher",
       {{"depth", c.pusher.depth},
        {"width", c.pusher.width},
        {"height", c.pusher.height},
        {"clearance", c.pusher.clearance},
        {"speed", c.pusher.speed},
        {"approach", c.pusher.approach},
        {"drive", "mocap"}}},
      {"settle",
       {{"rest_linear", c.settle.rest_linear},
        {"rest_angular", c.settle.rest_angular},
        {"rest_steps", c.settle.rest_steps},
        {"max_time", c.settle.max_time}}},
      {"randomization",
       {{"friction", optional_range(c.randomization.friction)},
        {"density", optional_range(c.randomization.density)},
        {"pusher_width", optional_range(c.randomization.pusher_width)},
        {"pusher_depth", optional_range(c.randomization.pusher_depth)}}},
      {"shortcuts", {{"fast_forward", c.shortcuts.fast_forward}, {"sleep", c.shortcuts.sleep}}},
  };
  // Only when used, so that the metadata (and resuming) of every other generation is unchanged.
  if (c.scene.off_base > 0) j["scene"]["off_base"] = c.scene.off_base;
  if (c.scene.cylinders > 0) {
    j["scene"]["cylinders"] = {{"share", c.scene.cylinders},
                               {"lying", c.scene.lying},
                               {"radius", range_json(c.scene.cylinder_radius)},
                               {"height", range_json(c.scene.cylinder_height)}};
    j["physics"]["rolling"] = c.physics.rolling;
    j["physics"]["torsional"] = c.physics.torsional;
    j["physics"]["cylinder_contacts"] = {{"method", "separating axes"}, {"sides", kCylinderContactSides}};
  }
  if (c.settle.resettle_time > 0) j["settle"]["resettle_time"] = c.settle.resettle_time;
  if (c.randomization.object_friction)
    j["randomization"]["object_friction"] = law_json(*c.randomization.object_friction);
  if (c.randomization.object_density) j["randomization"]["object_density"] = law_json(*c.randomization.object_density);
  if (shard.count > 1) j["shard"] = {{"index", shard.index}, {"count", shard.count}};
  return j.dump();
}

}  // namespace pushgn::datagen
