// Candidate scoring (docs/planner.md, "Choosing a push").
#include "planner/scoring.hpp"

#include <algorithm>
#include <limits>

#include "planner/relations.hpp"

namespace pushgn::detail {

Outcome score_outcome(const Scene& initial, const Scene& after, const Goal& goal, std::span<const char> movable,
                      double length, const PlanOptions& options) {
  Outcome o;
  o.margin = std::numeric_limits<double>::infinity();
  bool holds = true, robust = true;
  for (const Relation& r : goal.relations) {
    const RelationResult res = evaluate_relation(after, r, goal.frame, goal.thresholds);
    holds = holds && res.holds;
    robust = robust && res.margin >= (is_directional(r.kind) ? options.robust_margin_deg : options.robust_margin_m);
    o.margin = std::min(o.margin, res.normalized_margin);
    o.violation += std::max(0.0, -res.normalized_margin);
    // Overlapping footprints break a directional relation however good the angle is.
    if (is_directional(r.kind) && res.gap < 0) o.violation += -res.gap / goal.thresholds.near_gap;
  }
  bool still = true;
  const RelationThresholds& th = goal.thresholds;
  for (int i = 0; i < static_cast<int>(after.objects.size()); ++i) {
    if (!must_stay_put(goal, movable, i)) continue;
    const StayPutResult s = stay_put_of(initial, after, i, th);
    const double moved = s.moved / th.stay_move, turned = s.turned_deg / th.stay_turn_deg;
    o.disturbance += std::max(moved, turned);
    if (goal.stay_put) {
      still = still && s.ok;
      robust = robust && moved <= options.robust_stay_fraction && turned <= options.robust_stay_fraction;
      o.violation += std::max(0.0, moved - 1.0) + std::max(0.0, turned - 1.0) + (s.ok ? 0.0 : 1e-3);
    }
  }
  o.satisfied = holds && still;
  o.nominal = o.satisfied;
  o.failing = o.satisfied ? 0 : 1;
  // Boxes cannot interpenetrate: a prediction where two footprints overlap by more than the
  // margin is a model error, not an outcome to rely on.
  for (std::size_t i = 0; robust && o.satisfied && i < after.objects.size(); ++i) {
    const Footprint fi = footprint(after.objects[i]);
    for (std::size_t j = i + 1; robust && j < after.objects.size(); ++j) {
      robust = footprint_gap(fi, footprint(after.objects[j])) >= -options.robust_margin_m;
    }
  }
  o.robust = o.satisfied && robust;
  if (o.satisfied) o.violation = 0;
  o.length = length;
  o.utility = o.margin - options.weight_disturbance * o.disturbance - options.weight_length * length;
  return o;
}

bool better(const Outcome& a, const Outcome& b) {
  if (a.satisfied != b.satisfied) return a.satisfied;
  if (a.robust != b.robust) return a.robust;
  if (!a.satisfied) {
    // Under pose noise: a push that succeeds as seen, and from more of the copies, is the better
    // bet (the robot acts on the nominal prediction; without copies these are all equal).
    if (a.nominal != b.nominal) return a.nominal;
    if (a.failing != b.failing) return a.failing < b.failing;
    if (a.violation != b.violation) return a.violation < b.violation;
  }
  return a.utility > b.utility;
}

}  // namespace pushgn::detail
