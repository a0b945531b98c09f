// Convex-hull-in-strip extents and rectangle overlap, exact for the shapes the generator uses.
#include "planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushgn::datagen {

std::array<Vec2, 8> projected_corners(const Object& box) {
  const Mat3& r = box.rotation;
  std::array<Vec2, 8> out{};
  for (int i = 0; i < 8; ++i) {
    const double lx = (i & 1 ? 0.5 : -0.5) * box.size[0];
    const double ly = (i & 2 ? 0.5 : -0.5) * box.size[1];
    const double lz = (i & 4 ? 0.5 : -0.5) * box.size[2];
    out[i] = {box.position[0] + r[0] * lx + r[1] * ly + r[2] * lz, box.position[1] + r[3] * lx + r[4] * ly + r[5] * lz};
  }
  return out;
}

std::optional<Interval> strip_extent(std::span<const Vec2> points, Vec2 origin, Vec2 direction, double half_width) {
  // The hull's part in the strip is convex; its extreme points are hull points inside the strip or
  // crossings of hull edges with the strip's borders. Every pair of points spans a segment inside the
  // hull, so testing all pairs covers all hull edges without building the hull.
  constexpr std::size_t kMaxPoints = 16;
  std::array<Vec2, kMaxPoints> local{};
  const std::size_t n = std::min(points.size(), kMaxPoints);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = points[i].x - origin.x, dy = points[i].y - origin.y;
    local[i] = {dx * direction.x + dy * direction.y, -dx * direction.y + dy * direction.x};
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(local[i].y) <= half_width) take(local[i].x);
    for (std::size_t j = i + 1; j < n; ++j) {
      for (double border : {-half_width, half_width}) {
        const double a = local[i].y - border, b = local[j].y - border;
        if ((a < 0) == (b < 0)) continue;  // the segment does not cross this border
        const double t = a / (a - b);
        take(local[i].x + t * (local[j].x - local[i].x));
      }
    }
  }
  if (lo > hi) return std::nullopt;
  return Interval{lo, hi};
}

namespace {

std::array<Vec2, 4> rect_corners(const Rect& r) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw), hx = r.length / 2, hy = r.width / 2;
  std::array<Vec2, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const double lx = i & 1 ? hx : -hx, ly = i & 2 ? hy : -hy;
    out[i] = {r.centre.x + c * lx - s * ly, r.centre.y + s * lx + c * ly};
  }
  return out;
}

// True if the projections of both corner sets onto `axis` are disjoint.
bool separated(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b, Vec2 axis) {
  double a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY;
  for (const Vec2& p : a) {
    const double v = p.x * axis.x + p.y * axis.y;
    a_lo = std::min(a_lo, v), a_hi = std::max(a_hi, v);
  }
  for (const Vec2& p : b) {
    const double v = p.x * axis.x + p.y * axis.y;
    b_lo = std::min(b_lo, v), b_hi = std::max(b_hi, v);
  }
  return a_hi < b_lo || b_hi < a_lo;
}

}  // namespace

bool rectangles_overlap(const Rect& a, const Rect& b) {
  const auto ca = rect_corners(a), cb = rect_corners(b);
  for (double yaw : {a.yaw, b.yaw}) {
    const Vec2 x{std::cos(yaw), std::sin(yaw)}, y{-std::sin(yaw), std::cos(yaw)};
    if (separated(ca, cb, x) || separated(ca, cb, y)) return false;
  }
  return true;
}

}  // namespace pushgn::datagen
