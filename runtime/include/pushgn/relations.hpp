// Spatial relations between objects and goals made of them (docs/relations.md): what a plan must
// make true, evaluated on the objects' footprints in the viewer's frame.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pushgn/shape.hpp"  // footprints, on which the relations are defined
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// The viewer's axes on the table; relations are evaluated in this frame. Up is world z.
struct ViewerFrame {
  Vec3 right{1, 0, 0};
  Vec3 forward{0, 1, 0};  // away from the robot
};

// Checks a frame (finite, horizontal, non-zero, perpendicular, right x forward = up) and
// returns it with unit axes; throws Error naming `where` otherwise.
ViewerFrame validated_frame(const ViewerFrame& frame, const std::string& where);

enum class RelationKind { right_of, left_of, behind, in_front_of, near, apart };

// A binary relation between two objects of a scene, by index: kind(subject, reference).
struct Relation {
  RelationKind kind = RelationKind::right_of;
  int subject = 0;
  int reference = 1;
};

// Thresholds of the relations and of the stay-put constraint.
struct RelationThresholds {
  double sector_half_angle_deg = 45.0;  // directional relations: half-width of the sector
  double near_gap = 0.10;               // near: footprint gap <= this (m)
  double apart_gap = 0.10;              // apart: footprint gap >= this (m)
  double stay_move = 0.02;              // stay put: centre moves less than this (m)
  double stay_turn_deg = 10.0;          // stay put: turns less than this (deg)
};

// A conjunction of relations plus the stay-put constraint on every other object.
struct Goal {
  std::vector<Relation> relations;
  ViewerFrame frame;
  RelationThresholds thresholds;
  bool stay_put = true;  // objects that are no subject (nor pushed by the plan) must stay put
};

// One relation evaluated on one scene.
struct RelationResult {
  bool holds = false;
  double margin = 0;             // deg (directional) or m (near, apart); >= 0 iff inside the sector/threshold
  double normalized_margin = 0;  // margin / (sector half angle or gap threshold)
  double gap = 0;                // footprint gap (m), negative when the footprints overlap
  double angle_deg = 0;          // direction of subject from reference, from the right axis
};

// How one object that must stay put moved between two scenes.
struct StayPutResult {
  int object = 0;
  double moved = 0;       // m
  double turned_deg = 0;  // deg
  bool ok = true;
};

// A goal evaluated on the scene after a plan, compared with the scene before it.
struct GoalResult {
  bool satisfied = false;  // every relation holds and (if enabled) everything else stayed put
  std::vector<RelationResult> relations;
  std::vector<StayPutResult> stay_put;  // only objects the constraint applies to
};

// The name of a relation kind as in goal strings, e.g. "right_of".
const char* relation_name(RelationKind kind);

// "right_of(brown_box, orange_box)" with the scene's names (or indices for unnamed objects).
std::string relation_to_string(const Relation& relation, const Scene& scene);

// The goal's relations as goal text ("right_of(a, b) and near(a, c)"), what parse_goal reads back.
std::string goal_to_string(const Goal& goal, const Scene& scene);

// Whether the relation is one of the four directions (right_of, left_of, behind, in_front_of).
bool is_directional(RelationKind kind);

// Evaluates one relation on a scene; throws Error if an index is out of range.
RelationResult evaluate_relation(const Scene& scene, const Relation& relation, const ViewerFrame& frame,
                                 const RelationThresholds& thresholds = {});

// Evaluates a goal on `after`; stay-put compares with `before` for every object that is neither a
// subject nor marked in `movable` (indexed by object; empty = none).
GoalResult evaluate_goal(const Scene& before, const Scene& after, const Goal& goal, std::span<const char> movable = {});

// Parses "right_of(a, b)", several joined by "and" or "&"; objects by name or index. Throws
// Error naming the unknown relation/object or the position of a syntax error.
std::vector<Relation> parse_relations(std::string_view text, const Scene& scene);

// A goal of the parsed relations, default frame, thresholds and stay-put.
Goal parse_goal(std::string_view text, const Scene& scene);

}  // namespace pushgn
#pragma GCC visibility pop
