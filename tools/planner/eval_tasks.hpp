// Closed-loop evaluation tasks: random scenes of the generator's distribution, random relation
// goals that do not hold yet, and executing pushes in MuJoCo.
#pragma once

#include <cstdint>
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

// Task `index` of a seeded set: 2-5 boxes, a relation drawn uniformly (kind, subject, reference)
// among those that do not hold, stay-put on. Deterministic in (config, seed, index).
EvalTask make_task(const datagen::GeneratorConfig& config, std::uint64_t seed, std::uint64_t index);

// Executes pushes one after another in one MuJoCo scene started from `scene`, each starting before
// its target's actual pose; returns the final scene.
Scene execute_pushes(const EvalTask& task, const datagen::GeneratorConfig& config, const std::vector<Push>& pushes,
                     const std::vector<int>& targets);

// The no-model floor: push the subject of the first failing relation straight towards where the
// relation would hold (a sector's centre line, or closer / farther for near / apart).
Push heuristic_push(const Scene& scene, const Goal& goal, const Pusher& pusher, int& target);

}  // namespace pushgn::cli
