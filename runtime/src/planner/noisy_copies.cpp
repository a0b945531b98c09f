// Pose noise: the copies' shifts, drawn once per plan() call, and the worst-of-copies scores.
#include "planner/noisy_copies.hpp"

#include <algorithm>
#include <cmath>

#include "planner/plan_context.hpp"
#include "planner/random.hpp"
#include "pushgn/geometry.hpp"

namespace pushgn::detail {

NoisyCopies::NoisyCopies(const PlanOptions& opt, const Scene& initial) {
  if (opt.noise_samples == 0 || (opt.pose_noise_m == 0 && opt.pose_noise_deg == 0)) return;
  Rng rng(opt.seed ^ 0x6e6f697365636f70ull);
  shifts_.resize(static_cast<std::size_t>(opt.noise_samples));
  for (std::vector<Shift>& copy : shifts_) {
    copy.resize(initial.objects.size());
    for (Shift& s : copy) {
      s.dx = opt.pose_noise_m * rng.normal();
      s.dy = opt.pose_noise_m * rng.normal();
      s.yaw = opt.pose_noise_deg * M_PI / 180.0 * rng.normal();
    }
  }
  for (std::size_t k = 0; k < shifts_.size(); ++k) initial_.push_back(shifted(initial, k));
}

Scene NoisyCopies::shifted(const Scene& scene, std::size_t k) const {
  Scene out = scene;
  for (std::size_t i = 0; i < out.objects.size(); ++i) {
    const Shift& s = shifts_[k][i];
    out.objects[i] = moved_on_table(out.objects[i], s.dx, s.dy, s.yaw);
  }
  return out;
}

void keep_worst(Outcome& worst, const Outcome& o) {
  worst.failing += o.satisfied ? 0 : 1;
  worst.satisfied = worst.satisfied && o.satisfied;
  worst.robust = worst.robust && o.robust;
  worst.margin = std::min(worst.margin, o.margin);
  worst.violation = std::max(worst.violation, o.violation);
  worst.disturbance = std::max(worst.disturbance, o.disturbance);
  worst.utility = std::min(worst.utility, o.utility);
}

Outcome start_outcome(const PlanContext& ctx, const Node& root) {
  Outcome worst = score_outcome(ctx.initial, root.scene, ctx.goal, root.movable, 0.0, ctx.options);
  for (std::size_t k = 0; k < ctx.copies.size(); ++k) {
    keep_worst(worst, score_outcome(ctx.copies.initial(k), ctx.copies.shifted(root.scene, k), ctx.goal, root.movable,
                                    0.0, ctx.options));
  }
  return worst;
}

void score_noisy_copies(PlanContext& ctx, const std::vector<Node>& nodes, std::vector<Candidate>& cands,
                        std::size_t first) {
  if (first == cands.size()) return;
  const auto t0 = Clock::now();
  PlanBuffers& b = ctx.buffers;
  // Each node's copies once (a batch's candidates share a few nodes), then one per candidate.
  const std::size_t copies = ctx.copies.size();
  b.node_copies.assign(nodes.size() * copies, Scene{});
  b.parents.clear();
  b.copy_pushes.clear();
  for (std::size_t k = 0; k < copies; ++k) {
    for (std::size_t i = first; i < cands.size(); ++i) {
      Scene& copy = b.node_copies[static_cast<std::size_t>(cands[i].node) * copies + k];
      if (copy.objects.empty()) copy = ctx.copies.shifted(nodes[cands[i].node].scene, k);
      b.parents.push_back(copy);
      b.copy_pushes.push_back(cands[i].push);
    }
  }
  ctx.model.predict(b.parents, b.copy_pushes, b.copy_out);
  ++ctx.expansions;  // a model batch (the copies are not candidates: FilterCounts counts those)
  const auto t1 = Clock::now();
  ctx.timing.predict += ms_between(t0, t1);
  const std::size_t m = cands.size() - first;
  std::vector<char> movable;
  for (std::size_t i = first; i < cands.size(); ++i) {
    Candidate& c = cands[i];
    const Node& parent = nodes[c.node];
    movable = parent.movable;
    movable[c.params.target] = 1;
    Outcome& worst = c.outcome;
    for (std::size_t k = 0; k < copies; ++k) {
      const Scene& after = b.copy_out[k * m + (i - first)];
      if (after.objects.size() != parent.scene.objects.size())
        throw Error("plan: the outcome model changed the object count");
      Outcome o =
          score_outcome(ctx.copies.initial(k), after, ctx.goal, movable, parent.length + c.path.length, ctx.options);
      if (predicted_into_obstacle(ctx.world, b.parents[k * m + (i - first)], after)) {  // a failure from this copy
        o.satisfied = o.robust = false;
        o.violation = std::max(o.violation, 1.0);
      }
      keep_worst(worst, o);
    }
    if (!worst.satisfied && worst.violation == 0) worst.violation = 1e-3;  // failing in some copy
  }
  ctx.timing.scoring += ms_between(t1, Clock::now());
}

}  // namespace pushgn::detail
