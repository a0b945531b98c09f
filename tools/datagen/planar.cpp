// Convex-hull-in-strip extents, exact for any convex outline.
#include "datagen/planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pushgn::datagen {

std::optional<Interval> strip_extent(std::span<const Point2> points, Point2 origin, Point2 direction,
                                     double half_width) {
  // The hull's part in the strip is convex; its extreme points are hull points inside the strip or
  // crossings of hull edges with the strip's borders. Every pair of points spans a segment inside the
  // hull, so testing all pairs covers all hull edges without building the hull.
  constexpr auto kMaxPoints = static_cast<std::size_t>(kMaxSupportPoints);
  if (points.size() > kMaxPoints)
    throw Error("strip extent: " + std::to_string(points.size()) + " points, at most " + std::to_string(kMaxPoints));
  std::array<Point2, kMaxPoints> local{};
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = points[i][0] - origin[0], dy = points[i][1] - origin[1];
    local[i] = {dx * direction[0] + dy * direction[1], -dx * direction[1] + dy * direction[0]};
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(local[i][1]) <= half_width) take(local[i][0]);
    for (std::size_t j = i + 1; j < n; ++j) {
      for (double border : {-half_width, half_width}) {
        const double a = local[i][1] - border, b = local[j][1] - border;
        if ((a < 0) == (b < 0)) continue;  // the segment does not cross this border
        const double t = a / (a - b);
        take(local[i][0] + t * (local[j][0] - local[i][0]));
      }
    }
  }
  if (lo > hi) return std::nullopt;
  return Interval{lo, hi};
}

}  // namespace pushgn::datagen
