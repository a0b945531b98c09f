// The hand trajectory of a push and the choice of arm and hand yaw.
#pragma once

#include "pushgn/planner.hpp"

namespace pushgn::detail {

// home -> start -> endpoint -> start -> home, with the best-scoring arm and hand yaw.
Trajectory make_trajectory(const PlannerSetup& setup, const ArmYawScorer& scorer, const Vec3& start, const Push& push);

}  // namespace pushgn::detail
