// Per-object motion measures used by the generator's flags and by the dataset statistics.
#include "dataset/motion.hpp"

#include <algorithm>
#include <cmath>

#include "pushgn/geometry.hpp"

namespace pushgn::data {

double position_change(const Object& b, const Object& a) {
  return std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1], a.position[2] - b.position[2]);
}

namespace {

// The angle between an axis line and the vertical, in [0, pi/2].
double axis_tilt(const Mat3& r) { return std::acos(std::min(1.0, std::abs(r[8]))); }

}  // namespace

double tilt_change(const Object& b, const Object& a) {
  switch (b.shape) {
    case ShapeKind::box:
      break;
    case ShapeKind::cylinder:  // rolling about a lying axis is no tilt
      return std::abs(axis_tilt(a.rotation) - axis_tilt(b.rotation));
  }
  // Row 2 of a world-from-object rotation is world up in object coordinates; compare it before and after.
  const double c = b.rotation[6] * a.rotation[6] + b.rotation[7] * a.rotation[7] + b.rotation[8] * a.rotation[8];
  return std::acos(std::clamp(c, -1.0, 1.0));
}

bool moved_nothing(const PushRecord& r) {
  for (std::size_t i = 0; i < r.before.objects.size(); ++i) {
    const Object& b = r.before.objects[i];
    const Object& a = r.after.objects[i];
    if (position_change(b, a) >= kMovedDistance || orientation_change(b, a) >= kMovedAngle) return false;
  }
  return true;
}

bool any_tipped(const PushRecord& r) {
  for (std::size_t i = 0; i < r.before.objects.size(); ++i) {
    if (tilt_change(r.before.objects[i], r.after.objects[i]) > kTippedTilt) return true;
  }
  return false;
}

bool any_off_base(const Scene& s) {
  // Entry (2, 2) of a world-from-object rotation is the cosine of the object z axis' angle to world up.
  const double min_cos = std::cos(kTippedTilt);
  for (const Object& o : s.objects) {
    if (o.shape == ShapeKind::box && o.rotation[8] < min_cos) return true;  // lying is a cylinder's own pose
  }
  return false;
}

bool any_off_base(const PushRecord& r) {
  if (any_off_base(r.before) || any_off_base(r.after)) return true;
  for (std::size_t i = 0; i < r.before.objects.size() && i < r.after.objects.size(); ++i) {
    const Object& b = r.before.objects[i];
    if (b.shape == ShapeKind::cylinder && tilt_change(b, r.after.objects[i]) > kTippedTilt) return true;
  }
  return false;
}

}  // namespace pushgn::data
