// Closed-loop evaluation tasks: random scenes of the generator's distribution, random relation
// goals that do not hold yet, and executing pushes in MuJoCo.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config.hpp"
#include "pushgn/planner.hpp"
#include "scene_model.hpp"

namespace pushgn::cli {

struct EvalTask {
  Scene scene;  // settled in MuJoCo
  Goal goal;
  datagen::ScenePhysics physics;
};

// Families of tasks (docs/planner.md, "Evaluation"):
//   basic:    2-5 boxes, one relation that does not hold yet, stay-put on;
//   clutter:  6-10 boxes (the region grown if they do not fit), one relation, stay-put on;
//   compound: 3-5 boxes, two relations sharing their subject, not both holding yet;
//   noisy:    basic tasks at even indices, clutter tasks at odd ones (run with pose noise).
enum class TaskFamily { basic, clutter, compound, noisy };

// "basic", "clutter", "compound" or "noisy".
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

// The scene as a camera with `noise` sees it; deterministic in (seed, task, observation).
Scene observe(const Scene& truth, const PoseNoise& noise, std::uint64_t seed, std::uint64_t task,
              std::uint64_t observation);

// Executes pushes one after another in one MuJoCo scene started from `scene`, each starting before
// its target's actual pose; returns the final scene.
Scene execute_pushes(const EvalTask& task, const datagen::GeneratorConfig& config, const std::vector<Push>& pushes,
                     const std::vector<int>& targets);

// The no-model floor: push the subject of the first failing relation straight towards where the
// relation would hold (a sector's centre line, or closer / farther for near / apart).
Push heuristic_push(const Scene& scene, const Goal& goal, const Pusher& pusher, int& target);

}  // namespace pushgn::cli
