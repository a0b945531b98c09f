// Pre-filters: reachable region, pusher start pose, first contact along the path; the post-filter:
// predicted moves into obstacles.
#include "planner/prefilter.hpp"

#include <array>
#include <cmath>

namespace pushgn::detail {
namespace {

constexpr int kRaysAcross = 5, kRaysUp = 3;  // 15 rays: one Embree packet of 16
constexpr double kInset = 1e-3;              // rays start just inside the face's border, not on its edges

bool inside(const ReachRegion& r, const Vec3& p) {
  return p[0] >= r.min[0] && p[0] <= r.max[0] && p[1] >= r.min[1] && p[1] <= r.max[1];
}

}  // namespace

PushPath push_path(const Scene& scene, int target, const Push& push, const Pusher& pusher) {
  PushPath p;
  p.start = push_start(scene.objects[target], push, pusher);
  p.length = std::hypot(push.endpoint[0] - p.start[0], push.endpoint[1] - p.start[1]);
  return p;
}

Verdict prefilter(const CollisionWorld& world, int target, const Push& push, const PushPath& path,
                  const PlannerSetup& setup) {
  if (!inside(setup.reachable, path.start) || !inside(setup.reachable, push.endpoint)) return Verdict::outside_reach;
  const Pusher& pusher = setup.pusher;
  const OrientedBox start_box = pusher_box(path.start, push.direction, pusher);
  if (world.box_hits_object(start_box) >= 0 || world.box_hits_obstacle(start_box)) return Verdict::start_collision;

  const double dx = push.direction[0], dy = push.direction[1];
  const Vec3 dir{dx, dy, 0.0};
  const double front = 0.5 * pusher.depth;
  std::array<Vec3, kRaysAcross * kRaysUp> origins;
  for (int i = 0; i < kRaysAcross; ++i) {
    const double across = (-0.5 + static_cast<double>(i) / (kRaysAcross - 1)) * (pusher.width - 2 * kInset);
    for (int j = 0; j < kRaysUp; ++j) {
      const double up =
          pusher.clearance + kInset + static_cast<double>(j) / (kRaysUp - 1) * (pusher.height - 2 * kInset);
      // Across = z x d = (-dy, dx).
      origins[i * kRaysUp + j] = {path.start[0] + front * dx - across * dy, path.start[1] + front * dy + across * dx,
                                  up};
    }
  }
  // The pusher travels along its own x axis, so the volume it sweeps is a box too: the start box
  // stretched by the travel. Testing that box is exact, where rays could pass either side of an
  // obstacle thinner than their spacing.
  if (world.has_obstacles()) {
    const Vec3 middle{path.start[0] + 0.5 * path.length * dx, path.start[1] + 0.5 * path.length * dy, path.start[2]};
    Pusher swept = pusher;
    swept.depth += path.length;
    if (world.box_hits_obstacle(pusher_box(middle, push.direction, swept))) return Verdict::obstacle_in_path;
  }
  const RayHit first = world.first_object_hit(origins, dir, path.length);
  const int first_object = first.object;
  if (first_object < 0) return Verdict::no_contact;
  if (first_object != target) return Verdict::other_object_first;
  return Verdict::pass;
}

void count_verdict(FilterCounts& c, Verdict v) {
  switch (v) {
    case Verdict::pass:
      break;
    case Verdict::outside_reach:
      ++c.outside_reach;
      break;
    case Verdict::start_collision:
      ++c.start_collision;
      break;
    case Verdict::no_contact:
      ++c.no_contact;
      break;
    case Verdict::other_object_first:
      ++c.other_object_first;
      break;
    case Verdict::obstacle_in_path:
      ++c.obstacle_in_path;
      break;
  }
}

bool predicted_into_obstacle(const CollisionWorld& world, const Scene& before, const Scene& after) {
  if (!world.has_obstacles()) return false;
  for (std::size_t i = 0; i < after.objects.size(); ++i) {
    const Vec3& a = after.objects[i].position;
    const Vec3& b = before.objects[i].position;
    if (std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < 1e-3) continue;
    if (world.box_hits_obstacle(box_of(after.objects[i]))) return true;
  }
  return false;
}

}  // namespace pushgn::detail
