// The search: sample, pre-filter, predict in batches, score; cross-entropy refinement around the
// elites; a beam over predicted scenes for plans of several pushes (docs/planner.md).
#include "planner/search.hpp"

#include <algorithm>
#include <cmath>

#include "planner/trajectory.hpp"

namespace pushgn::detail {
namespace {

// Which node and target to draw how many candidates for.
struct Group {
  int node = 0;
  int target = 0;
  int count = 0;
  bool clearing = false;
};

bool ranks_before(const Candidate& a, const Candidate& b) { return better(a.outcome, b.outcome); }

// Splits `total` over `n` shares as evenly as possible (earlier shares get the remainder).
int share(int total, int n, int i) { return total / n + (i < total % n ? 1 : 0); }

// Pre-filters freshly drawn candidates of one node (its scene already in the world).
void admit(PlanContext& ctx, const Node& node, int node_index, const Group& g, std::span<const PushParams> drawn,
           std::vector<Candidate>& out) {
  for (const PushParams& p : drawn) {
    ++ctx.counts.sampled;
    Candidate c;
    c.node = node_index;
    c.params = p;
    c.clearing = g.clearing;
    c.push = make_push(node.scene, p, ctx.setup.pusher);
    c.path = push_path(node.scene, p.target, c.push, ctx.setup.pusher);
    const Verdict v = prefilter(ctx.world, p.target, c.push, c.path, ctx.setup);
    count_verdict(ctx.counts, v);
    if (v == Verdict::pass) out.push_back(c);
  }
}

// Predicts and scores candidates [first, end) of `cands`; drops those the post-filter rejects.
void predict_and_score(PlanContext& ctx, const std::vector<Node>& nodes, std::vector<Candidate>& cands,
                       std::size_t first) {
  if (first == cands.size()) return;
  const auto t0 = Clock::now();
  PlanBuffers& b = ctx.buffers;
  b.pushes.clear();
  bool one_node = true;
  for (std::size_t i = first; i < cands.size(); ++i) {
    b.pushes.push_back(cands[i].push);
    one_node = one_node && cands[i].node == cands[first].node;
  }
  if (one_node) {
    ctx.model.predict(nodes[cands[first].node].scene, b.pushes, b.round_out);
  } else {
    b.parents.clear();
    for (std::size_t i = first; i < cands.size(); ++i) b.parents.push_back(nodes[cands[i].node].scene);
    ctx.model.predict(b.parents, b.pushes, b.round_out);
  }
  ctx.counts.predicted += static_cast<long long>(b.pushes.size());
  ++ctx.expansions;
  const auto t1 = Clock::now();
  ctx.timing.predict += ms_between(t0, t1);

  std::size_t kept = first;
  std::vector<char> movable;
  for (std::size_t i = first; i < cands.size(); ++i) {
    Candidate c = cands[i];
    Scene& after = b.round_out[i - first];
    const Node& parent = nodes[c.node];
    if (after.objects.size() != parent.scene.objects.size())
      throw Error("plan: the outcome model changed the object count");
    if (predicted_into_obstacle(ctx.world, parent.scene, after)) {
      ++ctx.counts.predicted_into_obstacle;
      continue;
    }
    movable = parent.movable;
    movable[c.params.target] = 1;
    c.outcome = score_outcome(ctx.initial, after, ctx.goal, movable, parent.length + c.path.length, ctx.options);
    c.predicted = static_cast<int>(ctx.predicted.size());
    ctx.predicted.push_back(std::move(after));
    cands[kept++] = c;
  }
  cands.resize(kept);
  ctx.timing.scoring += ms_between(t1, Clock::now());
  if (ctx.copies.size() > 0) score_noisy_copies(ctx, nodes, cands, first);
}

// One expansion: the groups' uniform samples, then cross-entropy rounds around the elites.
std::vector<Candidate> expand(PlanContext& ctx, const std::vector<Node>& nodes, const std::vector<Group>& groups,
                              int rounds, Rng& rng) {
  const PlanOptions& opt = ctx.options;
  std::vector<Candidate> cands;
  std::vector<PushParams> drawn;
  auto t0 = Clock::now();
  int current = -1;
  for (const Group& g : groups) {
    if (g.node != current) {
      ctx.world.set_objects(nodes[g.node].scene);
      current = g.node;
    }
    drawn.clear();
    for (int k = 0; k < g.count; ++k) drawn.push_back(sample_uniform(nodes[g.node].scene, g.target, rng));
    admit(ctx, nodes[g.node], g.node, g, drawn, cands);
  }
  ctx.timing.prefilter += ms_between(t0, Clock::now());
  predict_and_score(ctx, nodes, cands, 0);

  // The rounds asked for, then up to extra_rounds more while no candidate is predicted to reach
  // the goal robustly: effort goes where the goal is hard, not into every plan.
  const auto robust_success = [&] {
    for (const Candidate& c : cands) {
      if (c.outcome.satisfied && c.outcome.robust) return true;
    }
    return false;
  };
  for (int round = 0; !cands.empty(); ++round) {
    if (round >= rounds && (rounds == 0 || round >= rounds + opt.extra_rounds || robust_success())) break;
    t0 = Clock::now();
    // Elites: the best candidates so far, grouped by (node, target) in group order.
    std::vector<int> order(cands.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ranks_before(cands[a], cands[b]); });
    order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(opt.elite)));
    struct Fit {
      Group group;
      std::vector<PushParams> elites;
    };
    std::vector<Fit> fits;
    for (const Group& g : groups) {
      Fit f{g, {}};
      for (int i : order) {
        if (cands[i].node == g.node && cands[i].params.target == g.target) f.elites.push_back(cands[i].params);
      }
      if (!f.elites.empty()) fits.push_back(std::move(f));
    }
    // Refinement samples in proportion to each fit's elites (largest remainder, in order).
    const int total = opt.refine_candidates;
    const int elites = static_cast<int>(order.size());
    std::vector<int> quota(fits.size());
    int given = 0;
    for (std::size_t i = 0; i < fits.size(); ++i) {
      quota[i] = total * static_cast<int>(fits[i].elites.size()) / elites;
      given += quota[i];
    }
    for (std::size_t i = 0; given < total; i = (i + 1) % fits.size(), ++given) ++quota[i];
    const std::size_t first = cands.size();
    current = -1;
    for (std::size_t i = 0; i < fits.size(); ++i) {
      const Group& g = fits[i].group;
      if (g.node != current) {
        ctx.world.set_objects(nodes[g.node].scene);
        current = g.node;
      }
      const ParamDistribution dist = fit_distribution(fits[i].elites);
      drawn.clear();
      for (int k = 0; k < quota[i]; ++k) drawn.push_back(sample_distribution(nodes[g.node].scene, g.target, dist, rng));
      admit(ctx, nodes[g.node], g.node, g, drawn, cands);
    }
    ctx.timing.prefilter += ms_between(t0, Clock::now());
    predict_and_score(ctx, nodes, cands, first);
  }
  return cands;
}

// The partial plan `c` makes of its node.
Node child(const PlanContext& ctx, const std::vector<Node>& nodes, const Candidate& c) {
  const Node& parent = nodes[c.node];
  Node n;
  n.scene = ctx.predicted[c.predicted];
  n.steps = parent.steps;
  n.steps.push_back({c.push, c.params.target, c.path, n.scene});
  n.movable = parent.movable;
  n.movable[c.params.target] = 1;
  n.length = parent.length + c.path.length;
  return n;
}

// The plan ending at `end` (the root itself: no pushes).
Plan finish(const PlanContext& ctx, const Node& end, const Outcome& outcome) {
  Plan plan;
  for (const Step& s : end.steps) {
    PlannedPush p;
    p.push = s.push;
    p.target = s.target;
    p.start = s.path.start;
    p.length = s.path.length;
    p.predicted = s.after;
    p.trajectory = make_trajectory(ctx.setup, ctx.scorer, p.start, p.push);
    plan.pushes.push_back(std::move(p));
  }
  plan.result = evaluate_goal(ctx.initial, end.scene, ctx.goal, end.movable);
  plan.satisfied = plan.result.satisfied;
  plan.utility = outcome.utility;
  plan.robust = outcome.robust;
  return plan;
}

}  // namespace

Plan search(PlanContext& ctx, const Scene& scene, std::span<const char> pushed) {
  const Goal& goal = ctx.goal;
  const PlanOptions& opt = ctx.options;
  ctx.predicted.clear();
  Rng rng(opt.seed);

  const int n = static_cast<int>(scene.objects.size());
  std::vector<int> subjects, clearable;
  for (int i = 0; i < n; ++i) {
    bool subject = false, reference = false;
    for (const Relation& r : goal.relations) {
      subject = subject || r.subject == i;
      reference = reference || r.reference == i;
    }
    if (subject) subjects.push_back(i);
    if (!subject && !reference) clearable.push_back(i);
  }

  Node root;
  root.scene = scene;
  root.movable.assign(n, 0);
  for (std::size_t i = 0; i < pushed.size(); ++i) root.movable[i] = pushed[i] ? 1 : 0;
  // Under pose noise a goal that holds on the scene as seen but not from all of its noisy copies
  // is searched on: a push that makes it hold from every copy is taken, else the plan is to stay
  // unless the best push found fails in fewer of the copies.
  const Outcome now = start_outcome(ctx, root);
  if (now.satisfied) return finish(ctx, root, now);
  const auto unsatisfying = [&](const Node& end, const Outcome& attempt) {
    const bool stay = now.nominal && !(attempt.nominal && attempt.failing < now.failing);
    return stay ? finish(ctx, root, now) : finish(ctx, end, attempt);
  };

  std::vector<Node> beam = {root};
  // The best unsatisfying plan seen, returned (marked unsatisfied) when nothing reaches the goal.
  Candidate best_attempt;
  Node best_end;
  bool have_attempt = false;
  for (int depth = 1; depth <= opt.max_pushes; ++depth) {
    const bool last = depth == opt.max_pushes;
    const bool clearing = !last && !clearable.empty() && opt.clearing_width > 0;
    ctx.predicted.clear();
    std::vector<Group> groups;
    if (depth == 1) {
      // The paper's sampler: every candidate on the subjects, one batch.
      for (std::size_t s = 0; s < subjects.size(); ++s) {
        groups.push_back(
            {0, subjects[s], share(opt.candidates, static_cast<int>(subjects.size()), static_cast<int>(s)), false});
      }
    } else {
      for (int b = 0; b < static_cast<int>(beam.size()); ++b) {
        const int budget = share(opt.candidates, static_cast<int>(beam.size()), b);
        const int for_subjects = clearing ? budget - budget / 4 : budget;
        for (std::size_t s = 0; s < subjects.size(); ++s) {
          groups.push_back(
              {b, subjects[s], share(for_subjects, static_cast<int>(subjects.size()), static_cast<int>(s)), false});
        }
        if (!clearing) continue;
        for (std::size_t k = 0; k < clearable.size(); ++k) {
          groups.push_back({b, clearable[k],
                            share(budget - for_subjects, static_cast<int>(clearable.size()), static_cast<int>(k)),
                            true});
        }
      }
    }
    std::vector<Candidate> cands = expand(ctx, beam, groups, opt.refine_rounds, rng);
    std::stable_sort(cands.begin(), cands.end(), ranks_before);
    if (!cands.empty() && cands.front().outcome.satisfied) {
      return finish(ctx, child(ctx, beam, cands.front()), cands.front().outcome);
    }

    if (clearing && depth == 1) {
      // Nothing reached the goal directly: also try pushing other objects out of the way.
      std::vector<Group> clear_groups;
      for (std::size_t k = 0; k < clearable.size(); ++k) {
        clear_groups.push_back(
            {0, clearable[k], share(opt.candidates, static_cast<int>(clearable.size()), static_cast<int>(k)), true});
      }
      std::vector<Candidate> more = expand(ctx, beam, clear_groups, 0, rng);
      cands.insert(cands.end(), more.begin(), more.end());
      std::stable_sort(cands.begin(), cands.end(), ranks_before);
      if (!cands.empty() && cands.front().outcome.satisfied) {
        return finish(ctx, child(ctx, beam, cands.front()), cands.front().outcome);
      }
    }
    if (!cands.empty() && (!have_attempt || ranks_before(cands.front(), best_attempt))) {
      best_attempt = cands.front();
      best_end = child(ctx, beam, best_attempt);
      have_attempt = true;
    }
    if (last || cands.empty()) break;

    // The next beam: the best distinct partial plans, plus the best clearing pushes.
    std::vector<Node> next;
    std::vector<const Candidate*> picked;
    const auto distinct = [&](const Candidate& c) {
      for (const Candidate* p : picked) {
        if (p->node != c.node || p->params.target != c.params.target) continue;
        const double dyaw = std::abs(std::remainder(p->params.yaw - c.params.yaw, 2.0 * M_PI));
        const double doff = std::hypot(p->params.offset_x - c.params.offset_x, p->params.offset_y - c.params.offset_y);
        if (dyaw < 20.0 * M_PI / 180.0 && doff < 0.02) return false;
      }
      return true;
    };
    int taken = 0;
    for (const Candidate& c : cands) {
      if (taken == opt.beam_width) break;
      if (c.clearing || !distinct(c)) continue;
      picked.push_back(&c);
      ++taken;
    }
    if (clearing) {
      // Clearing pushes: least harm to the goal, then the largest move of the pushed object.
      std::vector<const Candidate*> clear;
      for (const Candidate& c : cands) {
        if (c.clearing) clear.push_back(&c);
      }
      const auto moved = [&](const Candidate* c) {
        const Vec3& a = ctx.predicted[c->predicted].objects[c->params.target].position;
        const Vec3& b = beam[c->node].scene.objects[c->params.target].position;
        return std::hypot(a[0] - b[0], a[1] - b[1]);
      };
      std::stable_sort(clear.begin(), clear.end(), [&](const Candidate* a, const Candidate* b) {
        return moved(a) - a->outcome.violation > moved(b) - b->outcome.violation;
      });
      taken = 0;
      for (const Candidate* c : clear) {
        if (taken == opt.clearing_width) break;
        if (!distinct(*c)) continue;
        picked.push_back(c);
        ++taken;
      }
    }
    for (const Candidate* c : picked) next.push_back(child(ctx, beam, *c));
    beam = std::move(next);
    if (beam.empty()) break;
  }

  if (!have_attempt) return unsatisfying(root, Outcome{});
  return unsatisfying(best_end, best_attempt.outcome);
}

}  // namespace pushgn::detail
