// Spatial relations in the viewer frame and the stay-put constraint (docs/relations.md).
#include "planner/relations.hpp"

#include <algorithm>
#include <cmath>

#include "pushgn/geometry.hpp"

namespace pushgn {
namespace {

constexpr double kDeg = 180.0 / M_PI;

// Angle in (-180, 180].
double wrap_deg(double a) {
  a = std::fmod(a, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  return a;
}

// Centre of the sector of a directional relation, degrees from the right axis.
double sector_centre(RelationKind kind) {
  switch (kind) {
    case RelationKind::right_of:
      return 0.0;
    case RelationKind::behind:
      return 90.0;
    case RelationKind::left_of:
      return 180.0;
    default:
      return -90.0;  // in_front_of
  }
}

Vec3 unit_horizontal(const Vec3& v, const std::string& where, const char* axis) {
  for (double x : v) {
    if (!std::isfinite(x)) throw Error(where + ": frame." + axis + " is not finite");
  }
  const double n = std::hypot(v[0], v[1], v[2]);
  if (n == 0) throw Error(where + ": frame." + axis + " is zero");
  if (std::abs(v[2]) > 1e-3 * n) throw Error(where + ": frame." + axis + " must be horizontal (z = 0)");
  const double h = std::hypot(v[0], v[1]);
  return {v[0] / h, v[1] / h, 0.0};
}

}  // namespace

ViewerFrame validated_frame(const ViewerFrame& frame, const std::string& where) {
  ViewerFrame f{unit_horizontal(frame.right, where, "right"), unit_horizontal(frame.forward, where, "forward")};
  const double dot = f.right[0] * f.forward[0] + f.right[1] * f.forward[1];
  if (std::abs(dot) > 1e-3) throw Error(where + ": frame.right and frame.forward must be perpendicular");
  if (f.right[0] * f.forward[1] - f.right[1] * f.forward[0] < 0) {
    throw Error(where + ": frame must be right-handed (right x forward = up)");
  }
  return f;
}

const char* relation_name(RelationKind kind) {
  switch (kind) {
    case RelationKind::right_of:
      return "right_of";
    case RelationKind::left_of:
      return "left_of";
    case RelationKind::behind:
      return "behind";
    case RelationKind::in_front_of:
      return "in_front_of";
    case RelationKind::near:
      return "near";
    case RelationKind::apart:
      return "apart";
  }
  return "?";
}

bool is_directional(RelationKind kind) { return kind != RelationKind::near && kind != RelationKind::apart; }

std::string relation_to_string(const Relation& r, const Scene& scene) {
  const auto name = [&](int i) {
    if (i >= 0 && static_cast<std::size_t>(i) < scene.objects.size() && !scene.objects[i].name.empty()) {
      return scene.objects[i].name;
    }
    return std::to_string(i);
  };
  return std::string(relation_name(r.kind)) + "(" + name(r.subject) + ", " + name(r.reference) + ")";
}

std::string goal_to_string(const Goal& goal, const Scene& scene) {
  std::string out;
  for (const Relation& r : goal.relations) out += (out.empty() ? "" : " and ") + relation_to_string(r, scene);
  return out;
}

RelationResult evaluate_relation(const Scene& scene, const Relation& r, const ViewerFrame& frame,
                                 const RelationThresholds& th) {
  const int n = static_cast<int>(scene.objects.size());
  if (r.subject < 0 || r.subject >= n || r.reference < 0 || r.reference >= n) {
    throw Error("relation " + std::string(relation_name(r.kind)) + ": object index out of range (scene has " +
                std::to_string(n) + " objects)");
  }
  const Object& a = scene.objects[r.subject];
  const Object& b = scene.objects[r.reference];
  RelationResult out;
  const double dx = a.position[0] - b.position[0], dy = a.position[1] - b.position[1];
  const double x = dx * frame.right[0] + dy * frame.right[1];
  const double y = dx * frame.forward[0] + dy * frame.forward[1];
  out.angle_deg = std::atan2(y, x) * kDeg;
  out.gap = footprint_gap(footprint(a), footprint(b));
  if (is_directional(r.kind)) {
    out.margin = th.sector_half_angle_deg - std::abs(wrap_deg(out.angle_deg - sector_centre(r.kind)));
    out.normalized_margin = out.margin / th.sector_half_angle_deg;
    // Coincident centres have no direction; such footprints overlap anyway.
    out.holds = out.margin >= 0 && out.gap >= 0 && (x != 0 || y != 0);
  } else if (r.kind == RelationKind::near) {
    // Touching is as near as boxes get: overlapping footprints earn no extra margin.
    out.margin = th.near_gap - std::max(out.gap, 0.0);
    out.normalized_margin = out.margin / th.near_gap;
    out.holds = out.margin >= 0;
  } else {
    out.margin = out.gap - th.apart_gap;
    out.normalized_margin = out.margin / th.apart_gap;
    out.holds = out.margin >= 0;
  }
  return out;
}

namespace detail {

StayPutResult stay_put_of(const Scene& before, const Scene& after, int i, const RelationThresholds& th) {
  const Object& b = before.objects[i];
  const Object& a = after.objects[i];
  StayPutResult s;
  s.object = i;
  s.moved = std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1], a.position[2] - b.position[2]);
  s.turned_deg = orientation_change(b, a) * kDeg;  // a cylinder: its axis line (its spin means nothing)
  s.ok = s.moved < th.stay_move && s.turned_deg < th.stay_turn_deg;
  return s;
}

bool is_subject(const Goal& goal, int i) {
  for (const Relation& r : goal.relations) {
    if (r.subject == i) return true;
  }
  return false;
}

bool must_stay_put(const Goal& goal, std::span<const char> movable, int i) {
  if (is_subject(goal, i)) return false;
  return static_cast<std::size_t>(i) >= movable.size() || !movable[i];
}

void check_relations(const Goal& goal, std::size_t n, const std::string& where) {
  if (goal.relations.empty()) throw Error(where + ": the goal has no relations");
  for (const Relation& r : goal.relations) {
    if (r.subject < 0 || r.reference < 0 || static_cast<std::size_t>(r.subject) >= n ||
        static_cast<std::size_t>(r.reference) >= n) {
      throw Error(where + ": " + relation_name(r.kind) + " names object " +
                  std::to_string(std::max(r.subject, r.reference)) + " but the scene has " + std::to_string(n));
    }
    if (r.subject == r.reference)
      throw Error(where + ": " + relation_name(r.kind) + " relates object " + std::to_string(r.subject) + " to itself");
  }
}

}  // namespace detail

GoalResult evaluate_goal(const Scene& before, const Scene& after, const Goal& goal, std::span<const char> movable) {
  if (before.objects.size() != after.objects.size()) {
    throw Error("evaluate_goal: scenes have " + std::to_string(before.objects.size()) + " and " +
                std::to_string(after.objects.size()) + " objects");
  }
  detail::check_relations(goal, after.objects.size(), "evaluate_goal");
  const ViewerFrame frame = validated_frame(goal.frame, "evaluate_goal");
  GoalResult out;
  out.satisfied = true;
  for (const Relation& r : goal.relations) {
    out.relations.push_back(evaluate_relation(after, r, frame, goal.thresholds));
    out.satisfied = out.satisfied && out.relations.back().holds;
  }
  if (!goal.stay_put) return out;
  for (int i = 0; i < static_cast<int>(after.objects.size()); ++i) {
    if (!detail::must_stay_put(goal, movable, i)) continue;
    out.stay_put.push_back(detail::stay_put_of(before, after, i, goal.thresholds));
    out.satisfied = out.satisfied && out.stay_put.back().ok;
  }
  return out;
}

}  // namespace pushgn
