// One plan() call's state, passed explicitly to every step of the search: the planner's parts it
// plans with, the call's checked inputs, its partial plans' vocabulary and its statistics. Nothing
// of it outlives the call (the Planner keeps only buffers, for their capacity).
#pragma once

#include <chrono>
#include <vector>

#include "planner/collision_world.hpp"
#include "planner/noisy_copies.hpp"
#include "planner/prefilter.hpp"
#include "planner/sampler.hpp"
#include "planner/scoring.hpp"
#include "pushgn/planner.hpp"

namespace pushgn::detail {

using Clock = std::chrono::steady_clock;

// Milliseconds from a to b.
inline double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// One push already in a partial plan.
struct Step {
  Push push;
  int target = 0;
  PushPath path;
  Scene after;  // predicted
};

// A partial plan: its pushes and the scene they are predicted to leave.
struct Node {
  Scene scene;
  std::vector<Step> steps;
  std::vector<char> movable;  // pushed by the plan so far: exempt from stay-put
  double length = 0;
};

// A candidate next push of a node, once it has passed the pre-filters.
struct Candidate {
  int node = 0;
  PushParams params;
  Push push;
  PushPath path;
  bool clearing = false;  // aimed at an object that is neither subject nor reference
  int predicted = -1;     // index of its predicted scene in PlanContext::predicted
  Outcome outcome;
};

// Model batches' inputs and outputs, kept by a Planner between calls for their capacity only.
struct PlanBuffers {
  std::vector<Push> pushes, copy_pushes;
  std::vector<Scene> parents, round_out, node_copies, copy_out;
};

// Everything one plan() call works with.
struct PlanContext {
  // The planner's parts and the call's inputs (checked: options in range, the goal's frame
  // validated); `initial` is the scene stay-put compares with.
  PlanContext(PushOutcomeModel& model, const PlannerSetup& setup, const ArmYawScorer& scorer, CollisionWorld& world,
              PlanBuffers& buffers, const Goal& goal, const PlanOptions& options, const Scene& initial)
      : model(model),
        setup(setup),
        scorer(scorer),
        world(world),
        buffers(buffers),
        goal(goal),
        options(options),
        initial(initial),
        copies(options, initial) {}

  PushOutcomeModel& model;
  const PlannerSetup& setup;
  const ArmYawScorer& scorer;
  CollisionWorld& world;  // its movable objects: the scene of the node being expanded
  PlanBuffers& buffers;
  const Goal& goal;
  const PlanOptions& options;
  const Scene& initial;
  NoisyCopies copies;            // of `initial`; none without pose noise
  std::vector<Scene> predicted;  // the current depth's predictions, by Candidate::predicted
  PlanTiming timing;             // prefilter, predict and scoring (plan() adds the total)
  FilterCounts counts;           // summed over the call's expansions
  int expansions = 0;            // model batches
};

}  // namespace pushgn::detail
