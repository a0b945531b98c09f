// Oriented boxes and the box-triangle separating axis test (Akenine-Moeller's 13 axes).
#include "planner/oriented_box.hpp"

#include <algorithm>
#include <cmath>

namespace pushgn::detail {
namespace {

using V = std::array<double, 3>;

V sub(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(const V& a, const V& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Expresses a world point in the box's frame (origin at its centre).
V to_box(const OrientedBox& box, const Vec3& p) {
  const V d = sub(p, box.centre);
  const Mat3& r = box.axes;
  return {r[0] * d[0] + r[3] * d[1] + r[6] * d[2], r[1] * d[0] + r[4] * d[1] + r[7] * d[2],
          r[2] * d[0] + r[5] * d[1] + r[8] * d[2]};
}

// True if `axis` separates the triangle (box frame) from the box [-h, h].
bool separates(const V& axis, const V& v0, const V& v1, const V& v2, const V& h) {
  const double p0 = dot(axis, v0), p1 = dot(axis, v1), p2 = dot(axis, v2);
  const double r = h[0] * std::abs(axis[0]) + h[1] * std::abs(axis[1]) + h[2] * std::abs(axis[2]);
  // A tiny tolerance keeps exactly touching faces apart (touching is no collision).
  const double eps = 1e-12 * (1.0 + r);
  return std::min({p0, p1, p2}) >= r - eps || std::max({p0, p1, p2}) <= -r + eps;
}

}  // namespace

OrientedBox box_of(const Object& o) {
  return {o.position, o.rotation, {0.5 * o.size[0], 0.5 * o.size[1], 0.5 * o.size[2]}};
}

OrientedBox pusher_box(const Vec3& centre, const Vec3& d, const Pusher& pusher) {
  const double n = std::hypot(d[0], d[1]);
  const double c = d[0] / n, s = d[1] / n;
  return {centre, {c, -s, 0, s, c, 0, 0, 0, 1}, {0.5 * pusher.depth, 0.5 * pusher.width, 0.5 * pusher.height}};
}

bool box_overlaps_triangle(const OrientedBox& box, const Vec3& a, const Vec3& b, const Vec3& c) {
  const V v0 = to_box(box, a), v1 = to_box(box, b), v2 = to_box(box, c);
  const V& h = box.half;
  const V e[3] = {sub(v1, v0), sub(v2, v1), sub(v0, v2)};
  const V axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const V& u : axes) {
    if (separates(u, v0, v1, v2, h)) return false;
  }
  const V normal = cross(e[0], e[1]);
  if (dot(normal, normal) > 0 && separates(normal, v0, v1, v2, h)) return false;
  for (const V& u : axes) {
    for (const V& edge : e) {
      const V axis = cross(u, edge);
      if (dot(axis, axis) > 1e-24 && separates(axis, v0, v1, v2, h)) return false;
    }
  }
  return true;
}

}  // namespace pushgn::detail
