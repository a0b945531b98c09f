// Validation and the canonical metadata of a generator configuration.
#include "datagen/config.hpp"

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

void require_positive(double v, const std::string& name) {
  require(std::isfinite(v) && v > 0, name + " must be positive");
}

void require_range(const Range& r, const std::string& name, bool positive) {
  require(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi, name + " must be a range lo:hi with lo <= hi");
  if (positive) require(r.lo > 0, name + " must be positive");
}

void require_fraction(double v, const std::string& name) {
  require(std::isfinite(v) && v >= 0 && v <= 1, name + " must be in [0, 1]");
}

}  // namespace

void validate(const GeneratorConfig& c) {
  require(c.scene.min_objects >= 1 && c.scene.min_objects <= c.scene.max_objects && c.scene.max_objects <= 64,
          "object counts must satisfy 1 <= min <= max <= 64");
  require_positive(c.scene.region_x, "region x");
  require_positive(c.scene.region_y, "region y");
  require_range(c.scene.size, "box size", true);
  require(c.scene.pushes >= 1, "pushes per scene must be at least 1");
  require(std::isfinite(c.scene.off_base) && c.scene.off_base >= 0 && c.scene.off_base <= 1,
          "off-base start fraction must be in [0, 1]");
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
  require_fraction(c.scene.cylinders, "cylinder share");
  require_fraction(c.scene.lying, "lying cylinder share");
  require_range(c.scene.cylinder_radius, "cylinder radius", true);
  require_range(c.scene.cylinder_height, "cylinder height", true);
  require(std::isfinite(c.physics.rolling) && c.physics.rolling >= 0, "rolling friction must be >= 0");
  require(std::isfinite(c.physics.torsional) && c.physics.torsional >= 0, "torsional friction must be >= 0");
  require(std::isfinite(c.settle.resettle_time) && c.settle.resettle_time >= 0, "resettle time must be >= 0");
  if (c.randomization.object_friction) {
    require_range(c.randomization.object_friction->range, "per-object friction range", true);
    require(!c.randomization.friction, "friction is drawn per scene or per object, not both");
  }
  if (c.randomization.object_density) {
    require_range(c.randomization.object_density->range, "per-object density range", true);
    require(!c.randomization.density, "density is drawn per scene or per object, not both");
  }
}

std::uint32_t dataset_format_version(const GeneratorConfig& c) {
  const bool v2 = c.scene.cylinders > 0 || c.randomization.object_friction || c.randomization.object_density ||
                  c.settle.resettle_time > 0;
  return v2 ? 2 : 1;
}

namespace {

// Reads `key` of object `j` into `out` when present; names the key when its type is wrong.
template <typename T>
void read(const json& j, const char* key, T& out, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return;
  try {
    out = j[key].get<T>();
  } catch (const json::exception&) {
    throw Error("dataset metadata: " + where + "." + key + " has the wrong type");
  }
}

void read_range(const json& j, const char* key, Range& out, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return;
  const json& r = j[key];
  if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number()) {
    throw Error("dataset metadata: " + where + "." + key + " must be a range [lo, hi]");
  }
  out = {r[0].get<double>(), r[1].get<double>()};
}

void read_optional_range(const json& j, const char* key, std::optional<Range>& out, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return;
  Range r;
  read_range(j, key, r, where);
  out = r;
}

void read_law(const json& j, const char* key, std::optional<ObjectLaw>& out, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return;
  const json& l = j[key];
  ObjectLaw law;
  read_range(l, "range", law.range, where + "." + key);
  std::string name = "uniform";
  read(l, "law", name, where + "." + key);
  if (name != "uniform" && name != "log-uniform")
    throw Error("dataset metadata: " + where + "." + key + ".law must be \"uniform\" or \"log-uniform\"");
  law.log_uniform = name == "log-uniform";
  out = law;
}

}  // namespace

void drop_writer_version(json& metadata) {
  if (metadata.is_object() && metadata.contains("generator") && metadata["generator"].is_object())
    metadata["generator"].erase("version");
}

GeneratorConfig config_from_metadata(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw Error("dataset metadata is not a JSON object");
  GeneratorConfig c;
  read(j, "seed", c.seed, "metadata");
  read(j, "scenes", c.scenes, "metadata");
  read(j, "pushes_per_scene", c.scene.pushes, "metadata");
  if (j.contains("scene")) {
    const json& s = j["scene"];
    Range objects{static_cast<double>(c.scene.min_objects), static_cast<double>(c.scene.max_objects)};
    read_range(s, "objects", objects, "scene");
    c.scene.min_objects = static_cast<int>(objects.lo);
    c.scene.max_objects = static_cast<int>(objects.hi);
    Range region{c.scene.region_x, c.scene.region_y};
    read_range(s, "region", region, "scene");
    c.scene.region_x = region.lo;
    c.scene.region_y = region.hi;
    read_range(s, "size", c.scene.size, "scene");
    read(s, "off_base", c.scene.off_base, "scene");
    if (s.contains("cylinders")) {
      const json& cyl = s["cylinders"];
      read(cyl, "share", c.scene.cylinders, "scene.cylinders");
      read(cyl, "lying", c.scene.lying, "scene.cylinders");
      read_range(cyl, "radius", c.scene.cylinder_radius, "scene.cylinders");
      read_range(cyl, "height", c.scene.cylinder_height, "scene.cylinders");
    }
  }
  const json physics = j.value("physics", json::object());
  read(physics, "timestep", c.physics.timestep, "physics");
  read(physics, "friction", c.physics.friction, "physics");
  read(physics, "density", c.physics.density, "physics");
  read(physics, "rolling", c.physics.rolling, "physics");
  read(physics, "torsional", c.physics.torsional, "physics");
  std::string cone = "pyramidal";
  read(physics, "cone", cone, "physics");
  if (cone != "pyramidal" && cone != "elliptic") throw Error("dataset metadata: unknown friction cone '" + cone + "'");
  c.physics.elliptic_cones = cone == "elliptic";
  const json pusher = j.value("pusher", json::object());
  read(pusher, "depth", c.pusher.depth, "pusher");
  read(pusher, "width", c.pusher.width, "pusher");
  read(pusher, "height", c.pusher.height, "pusher");
  read(pusher, "clearance", c.pusher.clearance, "pusher");
  read(pusher, "speed", c.pusher.speed, "pusher");
  read(pusher, "approach", c.pusher.approach, "pusher");
  const json settle = j.value("settle", json::object());
  read(settle, "rest_linear", c.settle.rest_linear, "settle");
  read(settle, "rest_angular", c.settle.rest_angular, "settle");
  read(settle, "rest_steps", c.settle.rest_steps, "settle");
  read(settle, "max_time", c.settle.max_time, "settle");
  read(settle, "resettle_time", c.settle.resettle_time, "settle");
  const json dr = j.value("randomization", json::object());
  read_optional_range(dr, "friction", c.randomization.friction, "randomization");
  read_optional_range(dr, "density", c.randomization.density, "randomization");
  read_optional_range(dr, "pusher_width", c.randomization.pusher_width, "randomization");
  read_optional_range(dr, "pusher_depth", c.randomization.pusher_depth, "randomization");
  read_law(dr, "object_friction", c.randomization.object_friction, "randomization");
  read_law(dr, "object_density", c.randomization.object_density, "randomization");
  const json shortcuts = j.value("shortcuts", json::object());
  read(shortcuts, "fast_forward", c.shortcuts.fast_forward, "shortcuts");
  read(shortcuts, "sleep", c.shortcuts.sleep, "shortcuts");
  validate(c);
  return c;
}

}  // namespace pushgn::datagen
