// The pictures the CLI draws: a plan on its scene, and a recorded push against its prediction.
#pragma once

#include <optional>
#include <string>

#include "pushgn/planner.hpp"

namespace pushgn::cli {

// Before (solid), after each push (translucent), push arrows numbered, the goal's relations.
std::string plan_svg(const PlanningScene& scene, const Goal& goal, const Plan& plan, const PlannerSetup& setup);

// A push record: before (solid), true after (outline), predicted after (translucent, if given).
std::string record_svg(const PushRecord& record, const std::optional<Scene>& predicted, const Pusher& pusher);

}  // namespace pushgn::cli
