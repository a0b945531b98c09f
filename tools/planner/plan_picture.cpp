// Composes the plan and record pictures from TopDownSvg layers.
#include "plan_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pushgn/geometry.hpp"
#include "svg.hpp"

namespace pushgn::cli {
namespace {

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string plan_svg(const PlanningScene& ps, const Goal& goal, const Plan& plan, const PlannerSetup& setup) {
  TopDownSvg svg;
  if (ps.reachable) svg.region(*ps.reachable);
  svg.obstacles(ps.obstacles);
  svg.scene(ps.scene, Look::solid, true);
  // The final prediction whole; before it, only the objects each earlier push moved.
  const Scene* previous = &ps.scene;
  for (std::size_t k = 0; k < plan.pushes.size(); ++k) {
    const PlannedPush& p = plan.pushes[k];
    if (k + 1 == plan.pushes.size()) {
      svg.scene(p.predicted, Look::translucent, false);
    } else {
      std::vector<char> moved(p.predicted.objects.size(), 0);
      for (std::size_t i = 0; i < p.predicted.objects.size(); ++i) {
        const Vec3& a = p.predicted.objects[i].position;
        const Vec3& b = previous->objects[i].position;
        moved[i] = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) > 0.01;
      }
      if (std::find(moved.begin(), moved.end(), 1) != moved.end()) svg.scene(p.predicted, Look::outline, false, moved);
    }
    svg.push(p.start, p.push, setup.pusher, static_cast<int>(k + 1));
    previous = &p.predicted;
  }
  svg.frame(goal.frame);
  svg.caption(std::string(plan.satisfied ? "goal reached (predicted)" : "goal NOT reached") + " with " +
              std::to_string(plan.pushes.size()) + (plan.pushes.size() == 1 ? " push" : " pushes"));
  svg.caption(std::string("solid: now; translucent: predicted end") +
              (plan.pushes.size() > 1 ? "; outline: after earlier pushes" : ""));
  for (std::size_t i = 0; i < goal.relations.size() && i < plan.result.relations.size(); ++i) {
    const RelationResult& r = plan.result.relations[i];
    const bool deg = is_directional(goal.relations[i].kind);
    svg.caption(relation_to_string(goal.relations[i], ps.scene) + (r.holds ? "  holds" : "  fails") + ", margin " +
                (deg ? fixed(r.margin, 1) + " deg" : fixed(100 * r.margin, 1) + " cm"));
  }
  for (const StayPutResult& s : plan.result.stay_put) {
    if (s.ok) continue;
    svg.caption("disturbed: " + object_label(ps.scene, static_cast<std::size_t>(s.object)) + " moves " +
                fixed(100 * s.moved, 1) + " cm, turns " + fixed(s.turned_deg, 1) + " deg");
  }
  return svg.str();
}

std::string record_svg(const PushRecord& record, const std::optional<Scene>& predicted, const Pusher& pusher) {
  TopDownSvg svg;
  svg.scene(record.before, Look::solid, true);
  svg.scene(record.after, Look::outline, false);
  if (predicted) svg.scene(*predicted, Look::translucent, false);
  // The pusher starts before the object its endpoint lies in (or the nearest one).
  int target = 0;
  double best = INFINITY;
  for (std::size_t i = 0; i < record.before.objects.size(); ++i) {
    const Vec3& c = record.before.objects[i].position;
    const double d = std::hypot(c[0] - record.push.endpoint[0], c[1] - record.push.endpoint[1]);
    if (d < best) best = d, target = static_cast<int>(i);
  }
  svg.push(push_start(record.before.objects[target], record.push, pusher), record.push, pusher, 1);
  svg.caption("solid: before; outline: true after" + std::string(predicted ? "; translucent: predicted after" : ""));
  if (predicted) {
    for (std::size_t i = 0; i < record.after.objects.size() && i < predicted->objects.size(); ++i) {
      const Object& t = record.after.objects[i];
      const Object& p = predicted->objects[i];
      const double err =
          std::hypot(t.position[0] - p.position[0], t.position[1] - p.position[1], t.position[2] - p.position[2]);
      svg.caption(object_label(record.after, i) + ": prediction off by " + fixed(100 * err, 1) + " cm, " +
                  fixed(orientation_change(t, p) * 180 / M_PI, 1) + " deg");
    }
  }
  return svg.str();
}

}  // namespace pushgn::cli
