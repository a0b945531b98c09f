// Table-plane geometry of boxes and the pusher's straight path, for sampling and collision-free checks.
#pragma once

#include <array>
#include <optional>
#include <span>

#include "pushgn/types.hpp"

namespace pushgn::datagen {

struct Vec2 {
  double x = 0, y = 0;
};

// A closed interval along the push direction.
struct Interval {
  double lo = 0, hi = 0;
};

// An upright rectangle on the table: centre, yaw, full side lengths.
struct Rect {
  Vec2 centre;
  double yaw = 0;
  double length = 0, width = 0;  // along the rotated x and y axes
};

// The eight corners of a box (any orientation) projected onto the table; their convex hull
// contains everything the box covers from above.
std::array<Vec2, 8> projected_corners(const Object& box);

// The part of the convex hull of `points` inside the strip |(p - origin) . left| <= half_width,
// left = direction rotated by +90 degrees, as an interval of (p - origin) . direction; nullopt when
// the hull misses the strip. `direction` must be a unit vector.
std::optional<Interval> strip_extent(std::span<const Vec2> points, Vec2 origin, Vec2 direction, double half_width);

// Whether two upright rectangles overlap (separating axis test; touching counts as overlap).
bool rectangles_overlap(const Rect& a, const Rect& b);

}  // namespace pushgn::datagen
