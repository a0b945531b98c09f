// Candidate pushes: the paper's sampler and the cross-entropy refinement around elites.
#pragma once

#include <span>

#include "planner/random.hpp"
#include "pushgn/pusher.hpp"

namespace pushgn::detail {

// A candidate in sampler coordinates: endpoint offset from the target's centre (world x, y)
// and push direction yaw.
struct PushParams {
  int target = 0;
  double offset_x = 0, offset_y = 0, yaw = 0;
};

// The push of a candidate on `scene` (endpoint at the pusher's centre height).
Push make_push(const Scene& scene, const PushParams& params, const Pusher& pusher);

// The paper's sampler: endpoint offset uniform inside the target's footprint, yaw uniform.
PushParams sample_uniform(const Scene& scene, int target, Rng& rng);

// Independent normal distribution of (offset_x, offset_y, yaw), yaw circular.
struct ParamDistribution {
  double mean_x = 0, mean_y = 0, mean_yaw = 0;
  double std_x = 0, std_y = 0, std_yaw = 0;
};

// Fits the distribution to elite candidates of one target (standard deviations floored).
ParamDistribution fit_distribution(std::span<const PushParams> elites);

// Draws a candidate from the distribution, keeping the endpoint inside the footprint.
PushParams sample_distribution(const Scene& scene, int target, const ParamDistribution& dist, Rng& rng);

}  // namespace pushgn::detail
