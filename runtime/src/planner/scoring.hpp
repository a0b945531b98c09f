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
  // Under pose noise an outcome is the worst of the nominal prediction and of every noisy copy's
  // (PlanOptions::noise_samples): whether the nominal one is a success, and how many of all
  // those scenes it fails in (0 when satisfied; 1 or 0 without copies).
  bool nominal = false;
  int failing = 0;
};

// Scores `after` (the predicted end of a plan starting at `initial`); `goal.frame` must be validated.
Outcome score_outcome(const Scene& initial, const Scene& after, const Goal& goal, std::span<const char> movable,
                      double length, const PlanOptions& options);

// The planner's preference: robust successes, then other successes, each by higher utility;
// unsatisfied ones (under pose noise: a nominal success first, then fewer failing copies) by
// smaller violation, then higher utility.
bool better(const Outcome& a, const Outcome& b);

}  // namespace pushgn::detail
