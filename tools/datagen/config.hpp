// Everything that determines a generated dataset: the scene and push distribution, physics, pusher.
// All of it is stored in the dataset's metadata (docs/datagen.md lists the defaults).
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "pushgn/types.hpp"

namespace pushgn::datagen {

// Bumped whenever the generator's procedure changes what a seed produces.
inline constexpr int kGeneratorRevision = 1;

struct Range {
  double lo = 0, hi = 0;
};

struct SceneParams {
  int min_objects = 1, max_objects = 5;   // object count, uniform
  double region_x = 1.0, region_y = 1.0;  // box centres uniform in this rectangle around the origin (m)
  Range size{0.05, 0.20};                 // every full edge length, uniform (m)
  int pushes = 200;                       // pushes per scene, executed one after another
  double off_base = 0;                    // chance that a box starts on one of its 4 other faces
  // Cylinders (docs/datagen.md, "Cylinders, per-object material, rolling and settling").
  double cylinders = 0;               // chance that an object is a cylinder
  double lying = 0;                   // chance that a cylinder with h >= 2r starts on its side
  Range cylinder_radius{0.02, 0.06};  // r, uniform (m)
  Range cylinder_height{0.05, 0.25};  // h, uniform (m)
};

struct PhysicsParams {
  double timestep = 0.002;  // s
  double friction = 0.6;    // sliding friction of every geom
  double density = 400;     // box density (kg/m^3)
  // MuJoCo's default pyramidal friction cones make sliding friction depend on the direction
  // relative to the world axes (a centred push drifts sideways by up to about 20 % of its length);
  // elliptic cones are isotropic and about 1.5x slower.
  bool elliptic_cones = true;
  // Scenes with cylinders: condim 6 on cylinder geoms, with this rolling and torsional friction (m).
  double rolling = 0.005;
  double torsional = 0.005;
};

// The generator's pusher: its body (pushgn::Pusher: width across the push, depth along it, height,
// clearance above the table, approach before the target's footprint) and how fast it moves.
struct PusherParams : Pusher {
  double speed = 0.2;  // m/s
};

struct SettleParams {
  double rest_linear = 1e-3;   // an object is at rest below this speed (m/s) ...
  double rest_angular = 0.01;  // ... and this angular speed (rad/s)
  int rest_steps = 5;          // the scene is at rest after this many consecutive resting steps
  double max_time = 1.0;       // or after this long (s)
  double resettle_time = 0;    // after a push recorded unsettled, settle unrecorded up to this long (s)
};

// A per-object draw: uniform or log-uniform over a range.
struct ObjectLaw {
  Range range;
  bool log_uniform = false;
};

// Per-scene draws (domain randomisation); an unset range keeps the fixed value. The per-object
// laws replace the scene's friction or density by one draw per object.
struct Randomization {
  std::optional<Range> friction, density, pusher_width, pusher_depth;
  std::optional<ObjectLaw> object_friction, object_density;
  bool any() const { return friction || density || pusher_width || pusher_depth; }
};

// Work the generator skips because it cannot change the outcome beyond the rest thresholds.
struct Shortcuts {
  bool fast_forward = true;  // the pusher's free flight while every object is at rest
  bool sleep = true;         // resting objects out of reach of anything moving are held still,
                             // outside the contact solver
};

struct GeneratorConfig {
  std::uint64_t seed = 0;
  std::uint64_t scenes = 0;  // scene ids 0..scenes-1 over all shards
  SceneParams scene;
  PhysicsParams physics;
  PusherParams pusher;
  SettleParams settle;
  Randomization randomization;
  Shortcuts shortcuts;
};

// A disjoint part of a generation: scene ids [first_scene, end_scene) of shard index/count.
struct Shard {
  std::uint64_t index = 0, count = 1;
  std::uint64_t first_scene(std::uint64_t scenes) const;
  std::uint64_t end_scene(std::uint64_t scenes) const;
};

// Throws Error naming the first parameter out of range.
void validate(const GeneratorConfig& config);
// The .pgnd format version a generation writes: 2 when it draws cylinders, material per object or
// resettles (what only version 2 records), else 1, so every other generation keeps its bytes.
std::uint32_t dataset_format_version(const GeneratorConfig& config);
// The settings a dataset's metadata (metadata_json, metadata.hpp) records, its inverse (shard aside). Keys it
// lacks keep the defaults, except the friction cone: data recorded without one predates elliptic
// cones and was pyramidal. Throws Error naming a malformed value.
GeneratorConfig config_from_metadata(const std::string& metadata_json);
// Removes what may differ between the runs of one generation, the pushgn version that wrote it
// ("generator"."version"): the generator's revision, not the library's version, says when a seed's
// pushes change, so a generation may be resumed or merged across pushgn releases of one revision.
void drop_writer_version(nlohmann::json& metadata);

}  // namespace pushgn::datagen
