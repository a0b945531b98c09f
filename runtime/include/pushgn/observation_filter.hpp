// Fusing a robot's noisy observations of a scene between pushes, for replanning (docs/planner.md,
// "Replanning").
#pragma once

#include <memory>

#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// Fuses a robot's noisy observations of one task's scene, taken between pushes, into the scene to
// plan on and the origin stay-put compares with. A box whose observations agree (within the noise)
// and which no executed push was predicted to move is estimated by the mean of its observations
// since it last moved, and, while it has not moved since the first observation, so is its origin:
// an untouched box then shows no displacement, where two noise draws would show one of about
// 1.4 times the noise. With no noise, observations pass through unchanged.
class ObservationFilter {
 public:
  // `pose_noise_m` (per axis) and `pose_noise_deg` (about the vertical): one standard deviation
  // of an observation, as PlanOptions'. Throws Error on a negative or non-finite value.
  ObservationFilter(double pose_noise_m, double pose_noise_deg);
  // A filter with the same noise and observations so far.
  ObservationFilter(const ObservationFilter& other);
  // Takes the same noise and observations as `other`.
  ObservationFilter& operator=(const ObservationFilter& other);
  // Takes over `other`'s state; `other` may then only be destroyed or assigned to.
  ObservationFilter(ObservationFilter&& other) noexcept;
  // Takes over `other`'s state; `other` may then only be destroyed or assigned to.
  ObservationFilter& operator=(ObservationFilter&& other) noexcept;
  ~ObservationFilter();

  // Adds an observation (the first fixes the object count; later ones must match it). Throws
  // Error on a mismatch or an invalid object.
  void observe(const Scene& seen);
  // Tells the filter the scene a push about to be executed is predicted to end in (predicted
  // from scene()): objects predicted to move by more than half the noise start a new estimate at
  // the next observation. Throws Error before the first observation or on a count mismatch.
  void expect(const Scene& predicted);
  // The estimate to plan on (the last observation, fused); empty before the first observation.
  const Scene& scene() const;
  // The first observation, fused for the boxes that have not moved since.
  const Scene& origin() const;

 private:
  struct State;  // the per-box tracks and the estimates (observation_filter.cpp)
  std::unique_ptr<State> state_;
};

}  // namespace pushgn
#pragma GCC visibility pop
