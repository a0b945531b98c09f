// Where a push starts, the arms that move it and the hand trajectory of a push (docs/planner.md).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// The pusher's centre at the start of a push on `target`: its front face `approach` before the
// target's footprint along -d; z = pusher.centre_z().
Vec3 push_start(const Object& target, const Push& push, const Pusher& pusher);

// One arm for the default scorer: reachable workspace is a shell around the shoulder.
struct Arm {
  std::string name;
  Vec3 shoulder{};
  double reach_min = 0.25, reach_max = 0.95;  // m, distance from the shoulder
  double wrist_yaw_limit_deg = 90.0;          // |hand yaw - arm yaw| allowed at a waypoint
};

// The default two arms: a robot standing at y = -0.55 m facing +y, shoulders 0.45 m above the
// table at x = -0.25 m (left) and +0.25 m (right).
std::vector<Arm> default_arms();

// Rates an arm and hand yaw for a push; integrators plug in their kinematics here.
class ArmYawScorer {
 public:
  virtual ~ArmYawScorer() = default;
  // Higher is better; a negative score means the arm cannot execute the push with this yaw.
  // `hand_yaw_rad` is the hand's yaw relative to the push direction, in [-pi/2, pi/2].
  virtual double score(const Arm& arm, std::span<const Vec3> contact_waypoints, const Push& push,
                       double hand_yaw_rad) const = 0;
};

// Default scorer: the smallest normalised margin, over the push's waypoints, to the arm's reach
// shell and wrist-yaw limit (a workspace proxy for the paper's distance to joint limits).
class WorkspaceScorer final : public ArmYawScorer {
 public:
  // min over waypoints of min(reach margin, wrist-yaw margin), each 1 at the comfortable centre.
  double score(const Arm& arm, std::span<const Vec3> contact_waypoints, const Push& push,
               double hand_yaw_rad) const override;
};

// The hand motion of one push: initial pose, start, endpoint, start, initial pose.
struct Trajectory {
  std::vector<Vec3> waypoints;
  int arm = -1;          // index into the planner's arms; -1 when no arm scored >= 0
  double hand_yaw = 0;   // rad, relative to the push direction
  double arm_score = 0;  // the scorer's value for the chosen arm and yaw
};

}  // namespace pushgn
#pragma GCC visibility pop
