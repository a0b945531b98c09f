// Material from observed pushes: each object's friction and mass as a belief, by scoring material
// hypotheses with the batched predictor against what the robot saw (docs/material-estimation.md).
//
//   pushgn::Predictor predictor(pushgn::Model::load("weights/pushgn-general-v4.pgnw"));
//   pushgn::MaterialEstimator estimator(predictor);
//   std::vector<pushgn::ObservedPush> seen = {{before, push, after, {0.08, 0.03}}};
//   std::vector<pushgn::MaterialBelief> belief = estimator.estimate(seen);
//   if (belief[0].touched) scene.objects[0].friction = belief[0].friction;  // plan with it
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "pushgn/model.hpp"
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// One push the robot executed and what it observed: the scene before and after (the same objects
// in the same order), the push, and the pusher that made it.
struct ObservedPush {
  Scene before;
  Push push;
  Scene after;
  Pusher pusher;
};

// What the observations say of one object's material: log-normal beliefs, the median and the
// standard deviation of the logarithm. An object that never moved keeps the prior (touched false).
struct MaterialBelief {
  bool touched = false;
  double friction = 0, ln_friction_sd = 0;  // sliding coefficient
  double mass = 0, ln_mass_sd = 0;          // kg
};

// The search's settings (docs/material-estimation.md, "Defaults").
struct MaterialEstimatorOptions {
  int hypotheses = 64;  // per iteration, 2..4096
  int iterations = 5;   // 1..100
  int elites = 16;      // 1..hypotheses
  std::uint64_t seed = 1;
};

// Estimates material with a predictor whose model has material inputs; holds its workspace, so
// one estimator serves one thread.
class MaterialEstimator {
 public:
  // Throws Error if the predictor's model has no material inputs or the options are out of range.
  explicit MaterialEstimator(Predictor& predictor, const MaterialEstimatorOptions& options = {});
  // One belief per object of the observed scene; throws Error naming a bad or inconsistent observation.
  std::vector<MaterialBelief> estimate(std::span<const ObservedPush> observed);
  // The prior belief of `object` (what estimate() returns for an object that never moved).
  static MaterialBelief prior(const Object& object);

 private:
  Predictor* predictor_;
  MaterialEstimatorOptions options_;
  std::vector<Scene> scenes_, predicted_;
  std::vector<Push> pushes_;
  std::vector<Pusher> pushers_;
};

}  // namespace pushgn
#pragma GCC visibility pop
