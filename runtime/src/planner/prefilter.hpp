// The geometric filters around the model: the pre-filters a candidate push passes before the
// model sees it, and the post-filter on its prediction.
#pragma once

#include "planner/collision_world.hpp"
#include "pushgn/planner.hpp"  // PlannerSetup, FilterCounts

namespace pushgn::detail {

enum class Verdict { pass, outside_reach, start_collision, no_contact, other_object_first, obstacle_in_path };

// A push's path: the pusher's start centre and its travel to the endpoint.
struct PushPath {
  Vec3 start{};
  double length = 0;
};

// The path of a push aimed at `target`.
PushPath push_path(const Scene& scene, int target, const Push& push, const Pusher& pusher);

// Runs the filters, cheapest first, on a push whose path is `path`; `world` holds `scene`'s
// objects. The pusher's front face casts a grid of rays along d over the whole travel.
Verdict prefilter(const CollisionWorld& world, int target, const Push& push, const PushPath& path,
                  const PlannerSetup& setup);

// Adds a verdict to the counts.
void count_verdict(FilterCounts& counts, Verdict verdict);

// The post-filter: whether the model moved an object of `before` into a static obstacle of
// `world` (`after` is `before` as predicted after a push).
bool predicted_into_obstacle(const CollisionWorld& world, const Scene& before, const Scene& after);

}  // namespace pushgn::detail
