// Oriented boxes (the pusher, an object's bounding box) and the exact box-triangle overlap test the
// collision queries rely on; objects' own surfaces come from pushgn/shape.hpp.
#pragma once

#include "pushgn/pusher.hpp"

namespace pushgn::detail {

// A solid box: centre, world-from-box rotation (row-major, columns = box axes), half extents.
struct OrientedBox {
  Vec3 centre{};
  Mat3 axes{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 half{};
};

// The solid box of an object: the object itself for a box, its bounding box in its own frame otherwise.
OrientedBox box_of(const Object& object);

// The pusher's box with its centre at `centre`, x along the push direction, z up.
OrientedBox pusher_box(const Vec3& centre, const Vec3& direction, const Pusher& pusher);

// Whether the solid box and the triangle (a, b, c) intersect (separating axis test, 13 axes).
bool box_overlaps_triangle(const OrientedBox& box, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace pushgn::detail
