// Prediction accuracy the way the paper's Table III reports it (docs/accuracy.md).
//
// Per object of every push: position error = distance between predicted and true box centres (cm);
// orientation error = geodesic angle between the predicted rotation (already projected to the
// nearest rotation) and the true one (degrees). Reported over all objects, over objects that truly
// moved more than 1 cm, per object count, beside the "no change" baseline (prediction = scene
// before the push, whose error is the true change), and as model error / mean true change.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "pushgn/types.hpp"

namespace pushgn::eval {

// Running mean and standard deviation (Welford; population std).
class RunningStats {
 public:
  // Adds one value.
  void add(double x);
  long long count() const { return n_; }
  double mean() const { return mean_; }
  double std() const;
  // {"mean":..,"std":..}
  nlohmann::json to_json() const;

 private:
  long long n_ = 0;
  double mean_ = 0, m2_ = 0;
};

// Model and baseline errors over one set of objects.
struct ErrorGroup {
  long long pushes = 0;
  RunningStats position_cm, orientation_deg;                    // model
  RunningStats baseline_position_cm, baseline_orientation_deg;  // no change = true change

  // Keys of `pushgn eval --json`: objects, position_error_cm, orientation_error_deg,
  // baseline_no_change, relative_to_mean_change (pushes only where counted).
  nlohmann::json to_json() const;
};

// Accumulates Table III over pushes.
class AccuracyTable {
 public:
  // Threshold of the "moved" subset, metres (the paper's 1 cm).
  static constexpr double kMovedThreshold = 0.01;

  // Adds one push: the scene before, the true scene after, and the predicted one (same objects,
  // same order). Throws Error if the object counts differ.
  void add(const Scene& before, const Scene& truth, const Scene& predicted);

  long long pushes() const { return all_.pushes; }
  const ErrorGroup& all() const { return all_; }
  const ErrorGroup& moved() const { return moved_; }

  // The JSON object `pushgn eval --json` prints (see docs/accuracy.md).
  nlohmann::json to_json() const;
  // The table `pushgn eval` prints.
  std::string to_text() const;

 private:
  ErrorGroup all_, moved_;
  std::map<int, ErrorGroup> by_count_all_, by_count_moved_;
  // Per shape and pose ("box", "standing cylinder", "lying cylinder"), all objects and moved > 1 cm;
  // reported only when some object is not a box, so box-only figures keep their bytes.
  std::map<std::string, ErrorGroup> by_shape_all_, by_shape_moved_;
  bool any_cylinder_ = false;
};

}  // namespace pushgn::eval
