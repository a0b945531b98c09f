// ObservationFilter: the mean of a box's observations while they agree and no push was predicted
// to move it.
#include <cmath>
#include <string>

#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"
#include "pushgn/planner.hpp"

namespace pushgn {

namespace {

// 99 % quantiles of the chi-square distribution with 1, 2 and 3 degrees of freedom: an
// observation this far (in units of its standard error) from the mean of the earlier ones is
// taken for a move. A false alarm only costs the averaging; a missed move biases the estimate, so
// the gate is not set wider.
constexpr double kGate[4] = {0.0, 6.635, 9.210, 11.345};
// Height changes are not observation noise (the noise keeps a box on its face): a box whose
// centre rose or sank by more than this tipped or was lifted.
constexpr double kHeightTolerance = 1e-3;
// Without noise in a component, observations must agree in it to rounding.
constexpr double kExact = 1e-9;

void check_noise(double v, const char* what) {
  if (!std::isfinite(v) || v < 0) throw Error(std::string("ObservationFilter: ") + what + " must be finite and >= 0");
}

}  // namespace

ObservationFilter::ObservationFilter(double pose_noise_m, double pose_noise_deg)
    : noise_m_(pose_noise_m), noise_rad_(pose_noise_deg * M_PI / 180.0) {
  check_noise(pose_noise_m, "pose_noise_m");
  check_noise(pose_noise_deg, "pose_noise_deg");
}

bool ObservationFilter::agrees(const Track& t, const Object& seen, double offsets[4]) const {
  // The observation relative to the segment's anchor: a planar move and a turn about the vertical.
  Mat3 turn{};  // seen R times anchor R^T
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += seen.rotation[3 * i + k] * t.anchor.rotation[3 * j + k];
      turn[3 * i + j] = s;
    }
  // Not a turn about the vertical (the box tipped, or the observation labels its axes another
  // way): a new segment, never an average of unlike poses.
  if (std::abs(turn[8] - 1.0) > 1e-6) return false;
  for (int a = 0; a < 3; ++a) offsets[a] = seen.position[a] - t.anchor.position[a];
  offsets[3] = std::atan2(turn[3], turn[0]);
  if (std::abs(offsets[2] - t.sum[2] / t.count) > kHeightTolerance) return false;
  // The new observation against the mean of the earlier ones: its error has variance
  // sigma^2 (1 + 1 / count).
  const double inflate = 1.0 + 1.0 / t.count;
  double d2 = 0;
  int dof = 0;
  const auto add = [&](double e, double sigma) {
    if (sigma > 0) {
      d2 += e * e / (sigma * sigma * inflate);
      ++dof;
      return true;
    }
    return std::abs(e) <= kExact;
  };
  const bool exact_ok = add(offsets[0] - t.sum[0] / t.count, noise_m_) &&
                        add(offsets[1] - t.sum[1] / t.count, noise_m_) &&
                        add(offsets[3] - t.sum[3] / t.count, noise_rad_);
  return exact_ok && d2 <= kGate[dof];
}

void ObservationFilter::observe(const Scene& seen) {
  for (std::size_t i = 0; i < seen.objects.size(); ++i)
    validate_object(seen.objects[i], "ObservationFilter::observe: object " + std::to_string(i));
  if (tracks_.empty()) {
    if (seen.objects.empty()) throw Error("ObservationFilter::observe: scene has no objects");
    tracks_.resize(seen.objects.size());
    for (std::size_t i = 0; i < seen.objects.size(); ++i) {
      tracks_[i].anchor = seen.objects[i];
      tracks_[i].count = 1;
    }
    estimate_ = origin_ = seen;
    return;
  }
  if (seen.objects.size() != tracks_.size()) {
    throw Error("ObservationFilter::observe: observation has " + std::to_string(seen.objects.size()) +
                " objects, the first had " + std::to_string(tracks_.size()));
  }
  const bool noise = noise_m_ > 0 || noise_rad_ > 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const Object& o = seen.objects[i];
    double offsets[4];
    if (noise && !t.reset && agrees(t, o, offsets)) {
      for (int a = 0; a < 4; ++a) t.sum[a] += offsets[a];
      ++t.count;
      Object fused = moved_on_table(t.anchor, t.sum[0] / t.count, t.sum[1] / t.count, t.sum[3] / t.count);
      fused.position[2] += t.sum[2] / t.count;
      estimate_.objects[i] = fused;
    } else {
      t = Track{o, {}, 1, false, false};
      estimate_.objects[i] = o;
    }
    if (t.since_first) origin_.objects[i] = estimate_.objects[i];
  }
}

void ObservationFilter::expect(const Scene& predicted) {
  if (tracks_.empty()) throw Error("ObservationFilter::expect: no observation yet");
  if (predicted.objects.size() != tracks_.size()) {
    throw Error("ObservationFilter::expect: predicted scene has " + std::to_string(predicted.objects.size()) +
                " objects, the observations " + std::to_string(tracks_.size()));
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Object& now = estimate_.objects[i];
    const Object& then = predicted.objects[i];
    const double moved = std::hypot(then.position[0] - now.position[0], then.position[1] - now.position[1]);
    const double turned = rotation_angle(now.rotation, then.rotation);
    if (!(moved <= 0.5 * noise_m_ && turned <= 0.5 * noise_rad_)) tracks_[i].reset = true;
  }
}

}  // namespace pushgn
