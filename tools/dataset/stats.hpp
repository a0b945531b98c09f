// Dataset statistics, the analogue of the paper's Table II.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dataset/dataset.hpp"

namespace pushgn::data {

// Running mean and standard deviation (Welford), so one pass over any size suffices.
class Moments {
 public:
  // Adds one value.
  void add(double x);
  std::uint64_t count() const { return n_; }
  double mean() const { return mean_; }
  // Population standard deviation; 0 for fewer than two values.
  double stddev() const;

 private:
  std::uint64_t n_ = 0;
  double mean_ = 0, m2_ = 0;
};

// Statistics over a group of pushes: every object of every push counts once.
struct MotionSummary {
  std::uint64_t pushes = 0;
  Moments position_cm;      // centre displacement per object
  Moments orientation_deg;  // rotation angle per object
  std::uint64_t moved_nothing = 0;
  std::uint64_t tipped = 0;
  std::uint64_t target_touched = 0;
  Moments steps;  // simulation steps per push
};

// Objects of one shape and pose at the push's start ("box", "standing cylinder": its axis within 45
// degrees of up, "lying cylinder"): every object of every push counts once.
struct ShapeSummary {
  Moments position_cm, orientation_deg;  // a cylinder's orientation: the angle between its axis lines
  Moments target_position_cm;            // of the pushed object alone
  std::vector<float> target_cm;          // the same values, for quantiles (4 bytes a push)
  std::uint64_t moved = 0;               // moved kMovedDistance or turned kMovedAngle
  std::uint64_t tipped = 0;              // tilted by more than kTippedTilt (tilt_change)
};

// How far motion reached across the gaps between objects (docs/datagen.md, "Interaction reach"):
// per push that moved an object the pusher's path did not touch, the smallest r such that every
// moved object is joined to the pushed ones by a chain of objects whose start footprints are at
// most r apart. An interaction graph with edges up to r (and to the objects in the pusher's path)
// cuts no chain the data holds.
struct InteractionReach {
  std::uint64_t pushes = 0;     // pushes that moved an object beyond the pusher's path
  std::vector<float> reach_cm;  // their r, for quantiles
};

// Table II: all pushes and pushes grouped by the scene's object count, and objects by shape.
struct DatasetStats {
  std::uint64_t scenes = 0;
  MotionSummary all;
  std::map<std::uint32_t, MotionSummary> by_object_count;
  std::map<std::string, ShapeSummary> by_shape;
  std::uint64_t unsettled = 0;  // pushes recorded with an object still moving (format version 2)
  InteractionReach reach;
};

// A push's interaction reach (InteractionReach; metres), or a negative value when it moved no
// object beyond the ones its pusher's path touches. The path is the strip of the pusher's width
// (the record's, else 0.10 m, the widest the generator draws) from the endpoint back by the
// target's bounding radius plus 0.15 m (approach and depth).
double interaction_reach(const PushRecord& record, std::uint32_t target);

// "box", "standing cylinder" or "lying cylinder": an object's shape and pose as by_shape, pushgn
// eval's per-shape rows and evalplan's lying count group it (standing: the axis within 45 degrees of
// vertical).
const char* shape_pose(const Object& object);

// Adds one push to the statistics.
void accumulate(DatasetStats& stats, const Sample& sample);
// Streams a dataset; with `only` set, counts that split only.
DatasetStats dataset_stats(const std::string& path, const Split* only = nullptr);
// A JSON object with every figure (for reports).
std::string stats_to_json(const DatasetStats& stats);
// A plain-text table with a row per object count and a total row.
std::string stats_to_table(const DatasetStats& stats);

}  // namespace pushgn::data
