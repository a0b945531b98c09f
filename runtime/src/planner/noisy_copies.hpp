// Planning under pose noise (PlanOptions::noise_samples): copies of the scene with every box moved
// by a draw of the perception error, and candidates ranked by their worst copy (docs/planner.md).
#pragma once

#include <cstddef>
#include <vector>

#include "planner/scoring.hpp"
#include "pushgn/planner.hpp"

namespace pushgn::detail {

struct PlanContext;  // planner/plan_context.hpp
struct Node;
struct Candidate;

// The copies of one plan() call: per copy, one planar move per box (the same for every candidate
// of the call), and the scene stay-put compares with moved alike (each copy is judged against its
// own start).
class NoisyCopies {
 public:
  // No copies.
  NoisyCopies() = default;
  // Draws the copies of `initial` for `options` (none without noise or samples), from a stream
  // of their own: the candidates drawn are those of a plan without copies.
  NoisyCopies(const PlanOptions& options, const Scene& initial);

  // How many copies there are (0: plan on the scene as given).
  std::size_t size() const { return shifts_.size(); }
  // `scene` with the boxes moved by copy k's shifts.
  Scene shifted(const Scene& scene, std::size_t k) const;
  // The scene stay-put compares with, moved by copy k's shifts.
  const Scene& initial(std::size_t k) const { return initial_[k]; }

 private:
  struct Shift {
    double dx, dy, yaw;
  };
  std::vector<std::vector<Shift>> shifts_;
  std::vector<Scene> initial_;
};

// Folds the outcome from one noisy copy into a candidate's (the nominal outcome and the copies
// before it); `nominal` stays the nominal prediction's.
void keep_worst(Outcome& worst, const Outcome& o);

// The scene as given, scored as a candidate is: the worst of it and of its noisy copies (each
// against the start scene shifted alike). A goal that holds only if the boxes are exactly where
// they seem may not hold at all.
Outcome start_outcome(const PlanContext& ctx, const Node& root);

// Predicts candidates [first, end) from every noisy copy of their nodes' scenes and keeps, per
// candidate, the worst of its outcomes (the nominal one included).
void score_noisy_copies(PlanContext& ctx, const std::vector<Node>& nodes, std::vector<Candidate>& cands,
                        std::size_t first);

}  // namespace pushgn::detail
