// Closed-loop evaluation tasks: random scenes of the generator's distribution, random relation
// goals that do not hold yet, and executing pushes in MuJoCo.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/scene_model.hpp"
#include "pushgn/planner.hpp"

namespace pushgn::cli {

struct EvalTask {
  Scene scene;  // settled in MuJoCo
  Goal goal;
  datagen::ScenePhysics physics;
  // Static fixtures (obstacles family): the boxes MuJoCo simulates, and the same fixtures as the
  // planner is told of them (plain boxes, and the L-shaped fixture as one triangle mesh).
  std::vector<Object> fixtures;
  Obstacles obstacles;
};

// Families of tasks (docs/planner.md, "Evaluation"):
//   basic:     2-5 boxes, one relation that does not hold yet, stay-put on;
//   clutter:   6-10 boxes (the region grown if they do not fit), one relation, stay-put on;
//   compound:  3-5 boxes, two relations sharing their subject, not both holding yet;
//   noisy:     basic tasks at even indices, clutter tasks at odd ones (run with pose noise);
//   obstacles: 2-5 boxes and 1-3 static fixtures among them (an L-shaped one given to the planner
//              as a mesh, the others boxes), one relation, stay-put on;
//   shapes:    2-6 objects, at least one a cylinder (each object one with chance
//              kShapesCylinderShare, a cylinder lying with chance kShapesLyingShare), one relation,
//              stay-put on;
//   crowded:   15-30 boxes (the region grown to hold them), one relation, stay-put on: the
//              crowded scenes of issue 42, beyond the 1-10 objects the general models saw.
enum class TaskFamily { basic, clutter, compound, noisy, obstacles, shapes, crowded };

// The shapes family's draws: the data spec v4's lying share (docs/data-spec-v4.md), more cylinders.
inline constexpr double kShapesCylinderShare = 0.5;
inline constexpr double kShapesLyingShare = 0.4;
// How long the shapes family lets a scene settle after a push (s; v4's --settle-time): a rolling
// cylinder takes longer than the 1 s boxes need.
inline constexpr double kShapesSettleTime = 3.0;

// "basic", "clutter", "compound", "noisy", "obstacles", "shapes" or "crowded".
const char* task_family_name(TaskFamily family);
// Parses a family name; throws Error listing the names otherwise.
TaskFamily parse_task_family(const std::string& name);

// Task `index` of a seeded set of `family`. Deterministic in (config, family, seed, index); the
// basic family's tasks are those of the evaluations before families existed.
EvalTask make_task(const datagen::GeneratorConfig& config, TaskFamily family, std::uint64_t seed, std::uint64_t index);

// Perception error: Gaussian noise on every observed box, position in x and y (m) and a rotation
// about the vertical (deg), which keeps a box on its face.
struct PoseNoise {
  double position_m = 0, yaw_deg = 0;
  bool any() const { return position_m > 0 || yaw_deg > 0; }
};

// The noisy family's perception error unless another is given: 5 mm and 2 deg.
inline constexpr PoseNoise kNoisyFamilyNoise{0.005, 2.0};

// The scene as a camera with `noise` sees it; deterministic in (seed, task, observation).
Scene observe(const Scene& truth, const PoseNoise& noise, std::uint64_t seed, std::uint64_t task,
              std::uint64_t observation);

// Executes pushes one after another in one MuJoCo scene started from `scene` (with the task's
// fixtures), each starting before its target's actual pose; returns the final scene and, in
// `fixture_hits` if given, how many of the pushes met a fixture with the pusher.
Scene execute_pushes(const EvalTask& task, const datagen::GeneratorConfig& config, const std::vector<Push>& pushes,
                     const std::vector<int>& targets, int* fixture_hits = nullptr);

// Whether the pusher, its centre moving straight from `start` to `end` with its x axis along the
// travel (as PushSimulator moves it), meets one of `fixtures`. MuJoCo makes no contacts between
// the pusher and the fixtures, so this is decided on geometry: the footprint of the box the
// pusher sweeps against each fixture's, and their heights.
bool pusher_meets_fixture(const Vec3& start, const Vec3& end, const Pusher& pusher,
                          const std::vector<Object>& fixtures);

// The no-model floor: push the subject of the first failing relation straight towards where the
// relation would hold (a sector's centre line, or closer / farther for near / apart).
Push heuristic_push(const Scene& scene, const Goal& goal, const Pusher& pusher, int& target);

}  // namespace pushgn::cli
