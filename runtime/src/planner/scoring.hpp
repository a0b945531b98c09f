// How good a predicted outcome is for a goal: satisfaction, margin, disturbance, push length.
#pragma once

#include <span>

#include "pushgn/planner.hpp"

namespace pushgn::detail {

struct Outcome {
  bool satisfied = false;
  bool robust = false;     // satisfied with the robustness margins of PlanOptions
  double margin = 0;       // smallest normalised relation margin
  double violation = 0;    // how far the goal is from holding (0 when it does)
  double disturbance = 0;  // sum over stay-put objects of max(moved / 2 cm, turned / 10 deg)
  double length = 0;       // pusher travel of the whole plan (m)
  double utility = 0;      // margin - w_d disturbance - w_l length
};

// Scores `after` (the predicted end of a plan starting at `initial`); `goal.frame` must be validated.
Outcome score_outcome(const Scene& initial, const Scene& after, const Goal& goal, std::span<const char> movable,
                      double length, const PlanOptions& options);

// The planner's preference: robust successes, then other successes, each by higher utility;
// unsatisfied ones by smaller violation, then higher utility.
bool better(const Outcome& a, const Outcome& b);

}  // namespace pushgn::detail
