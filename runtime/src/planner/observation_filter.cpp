// ObservationFilter: the mean of a box's observations while they agree and no push was predicted
// to move it.
#include "pushgn/observation_filter.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"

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

struct ObservationFilter::State {
  struct Track {
    Object anchor;            // first observation of the current segment
    double sum[4] = {};       // summed offsets from the anchor: x, y, z, yaw (radians)
    int count = 0;            // observations in the segment
    bool since_first = true;  // the segment began with the first observation
    bool reset = false;       // expect() predicted a move: start over at the next observation
  };
  // Whether `seen` agrees with the track's segment; its offsets from the anchor in `offsets`.
  bool agrees(const Track& t, const Object& seen, double offsets[4]) const;
  // ObservationFilter::observe and expect on this state.
  void observe(const Scene& seen);
  void expect(const Scene& predicted);

  double noise_m, noise_rad;
  std::vector<Track> tracks;
  Scene estimate, origin;
};

ObservationFilter::ObservationFilter(double pose_noise_m, double pose_noise_deg) {
  check_noise(pose_noise_m, "pose_noise_m");
  check_noise(pose_noise_deg, "pose_noise_deg");
  state_ = std::make_unique<State>(State{pose_noise_m, pose_noise_deg * M_PI / 180.0, {}, {}, {}});
}

ObservationFilter::ObservationFilter(const ObservationFilter& other) : state_(std::make_unique<State>(*other.state_)) {}

ObservationFilter& ObservationFilter::operator=(const ObservationFilter& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}

ObservationFilter::ObservationFilter(ObservationFilter&& other) noexcept = default;
ObservationFilter& ObservationFilter::operator=(ObservationFilter&& other) noexcept = default;
ObservationFilter::~ObservationFilter() = default;

const Scene& ObservationFilter::scene() const { return state_->estimate; }

const Scene& ObservationFilter::origin() const { return state_->origin; }

bool ObservationFilter::State::agrees(const Track& t, const Object& seen, double offsets[4]) const {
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
  const bool exact_ok = add(offsets[0] - t.sum[0] / t.count, noise_m) &&
                        add(offsets[1] - t.sum[1] / t.count, noise_m) &&
                        add(offsets[3] - t.sum[3] / t.count, noise_rad);
  return exact_ok && d2 <= kGate[dof];
}

void ObservationFilter::State::observe(const Scene& seen) {
  for (std::size_t i = 0; i < seen.objects.size(); ++i)
    validate_object(seen.objects[i], "ObservationFilter::observe: object " + std::to_string(i));
  if (tracks.empty()) {
    if (seen.objects.empty()) throw Error("ObservationFilter::observe: scene has no objects");
    tracks.resize(seen.objects.size());
    for (std::size_t i = 0; i < seen.objects.size(); ++i) {
      tracks[i].anchor = seen.objects[i];
      tracks[i].count = 1;
    }
    estimate = origin = seen;
    return;
  }
  if (seen.objects.size() != tracks.size()) {
    throw Error("ObservationFilter::observe: observation has " + std::to_string(seen.objects.size()) +
                " objects, the first had " + std::to_string(tracks.size()));
  }
  const bool noise = noise_m > 0 || noise_rad > 0;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    Track& t = tracks[i];
    const Object& o = seen.objects[i];
    double offsets[4];
    if (noise && !t.reset && agrees(t, o, offsets)) {
      for (int a = 0; a < 4; ++a) t.sum[a] += offsets[a];
      ++t.count;
      Object fused = moved_on_table(t.anchor, t.sum[0] / t.count, t.sum[1] / t.count, t.sum[3] / t.count);
      fused.position[2] += t.sum[2] / t.count;
      estimate.objects[i] = fused;
    } else {
      t = Track{o, {}, 1, false, false};
      estimate.objects[i] = o;
    }
    if (t.since_first) origin.objects[i] = estimate.objects[i];
  }
}

void ObservationFilter::State::expect(const Scene& predicted) {
  if (tracks.empty()) throw Error("ObservationFilter::expect: no observation yet");
  if (predicted.objects.size() != tracks.size()) {
    throw Error("ObservationFilter::expect: predicted scene has " + std::to_string(predicted.objects.size()) +
                " objects, the observations " + std::to_string(tracks.size()));
  }
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Object& now = estimate.objects[i];
    const Object& then = predicted.objects[i];
    const double moved = std::hypot(then.position[0] - now.position[0], then.position[1] - now.position[1]);
    const double turned = orientation_change(now, then);
    if (!(moved <= 0.5 * noise_m && turned <= 0.5 * noise_rad)) tracks[i].reset = true;
  }
}

void ObservationFilter::observe(const Scene& seen) { state_->observe(seen); }

void ObservationFilter::expect(const Scene& predicted) { state_->expect(predicted); }

}  // namespace pushgn
