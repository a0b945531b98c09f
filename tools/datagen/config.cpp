// Validation and the canonical metadata of a generator configuration.
#include "config.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "pushgn/types.hpp"
#include "pushgn/version.hpp"

namespace pushgn::datagen {

using nlohmann::json;

std::uint64_t Shard::first_scene(std::uint64_t scenes) const {
  return static_cast<std::uint64_t>(static_cast<unsigned __int128>(scenes) * index / count);
}

std::uint64_t Shard::end_scene(std::uint64_t scenes) const {
  return static_cast<std::uint64_t>(static_cast<unsigned __int128>(scenes) * (index + 1) / count);
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("invalid generator setting: " + what);
}

void require_positive(double v, const std::string& name) { require(std::isfinite(v) && v > 0, name + " must be positive"); }

void require_range(const Range& r, const std::string& name, bool positive) {
  require(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi, name + " must be a range lo:hi with lo <= hi");
  if (positive) require(r.lo > 0, name + " must be positive");
}

json range_json(const Range& r) { return json::array({r.lo, r.hi}); }

json optional_range(const std::optional<Range>& r) { return r ? range_json(*r) : json(nullptr); }

}  // namespace

void validate(const GeneratorConfig& c) {
  require(c.scene.min_objects >= 1 && c.scene.min_objects <= c.scene.max_objects && c.scene.max_objects <= 64,
          "object counts must satisfy 1 <= min <= max <= 64");
  require_positive(c.scene.region_x, "region x");
  require_positive(c.scene.region_y, "region y");
  require_range(c.scene.size, "box size", true);
  require(c.scene.pushes >= 1, "pushes per scene must be at least 1");
  require_positive(c.physics.timestep, "time step");
  require(c.physics.timestep <= 0.05, "time step must be at most 0.05 s");
  require_positive(c.physics.friction, "friction");
  require_positive(c.physics.density, "density");
  require_positive(c.pusher.depth, "pusher depth");
  require_positive(c.pusher.width, "pusher width");
  require_positive(c.pusher.height, "pusher height");
  require(std::isfinite(c.pusher.clearance) && c.pusher.clearance >= 0, "pusher clearance must be >= 0");
  require_positive(c.pusher.speed, "pusher speed");
  require(std::isfinite(c.pusher.approach) && c.pusher.approach >= 0, "pusher approach must be >= 0");
  require_positive(c.settle.rest_linear, "rest linear speed");
  require_positive(c.settle.rest_angular, "rest angular speed");
  require(c.settle.rest_steps >= 1, "rest steps must be at least 1");
  require_positive(c.settle.max_time, "settling time");
  if (c.randomization.friction) require_range(*c.randomization.friction, "friction range", true);
  if (c.randomization.density) require_range(*c.randomization.density, "density range", true);
  if (c.randomization.pusher_width) require_range(*c.randomization.pusher_width, "pusher width range", true);
  if (c.randomization.pusher_depth) require_range(*c.randomization.pusher_depth, "pusher depth range", true);
}

std::string metadata_json(const GeneratorConfig& c, const Shard& shard) {
  json j = {
      {"generator", {{"name", "pushgn datagen"}, {"version", kVersion}, {"revision", kGeneratorRevision}, {"mujoco", mj_versionString()}}},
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
  if (shard.count > 1) j["shard"] = {{"index", shard.index}, {"count", shard.count}};
  return j.dump();
}

}  // namespace pushgn::datagen
