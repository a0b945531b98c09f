// The search for a plan: the sampler and cross-entropy refinement of each expansion, and the beam
// over predicted scenes for plans of several pushes (docs/planner.md).
#pragma once

#include <span>

#include "planner/plan_context.hpp"

namespace pushgn::detail {

// Searches for a plan from `scene` (validated, as ctx's inputs) whose objects marked in `pushed`
// (per object; empty: none) were pushed on purpose before; the plan's statistics are left in
// ctx (counts, expansions, timing) for the caller.
Plan search(PlanContext& ctx, const Scene& scene, std::span<const char> pushed);

}  // namespace pushgn::detail
