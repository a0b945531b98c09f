// Trajectories, the default arms and the default workspace scorer.
#include "planner/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushgn {

std::vector<Arm> default_arms() {
  return {{"left", {-0.25, -0.55, 0.45}, 0.25, 0.95, 90.0}, {"right", {0.25, -0.55, 0.45}, 0.25, 0.95, 90.0}};
}

double WorkspaceScorer::score(const Arm& arm, std::span<const Vec3> waypoints, const Push& push,
                              double hand_yaw_rad) const {
  const double hand_yaw = std::atan2(push.direction[1], push.direction[0]) + hand_yaw_rad;
  const double half_shell = 0.5 * (arm.reach_max - arm.reach_min);
  const double limit = arm.wrist_yaw_limit_deg * M_PI / 180.0;
  double worst = std::numeric_limits<double>::infinity();
  for (const Vec3& p : waypoints) {
    const double vx = p[0] - arm.shoulder[0], vy = p[1] - arm.shoulder[1], vz = p[2] - arm.shoulder[2];
    const double r = std::hypot(vx, vy, vz);
    const double reach = std::min(r - arm.reach_min, arm.reach_max - r) / half_shell;
    // The forearm points roughly from the shoulder to the hand; the wrist turns the hand from there.
    const double deviation = std::abs(std::remainder(hand_yaw - std::atan2(vy, vx), 2.0 * M_PI));
    const double wrist = 1.0 - deviation / limit;
    worst = std::min({worst, reach, wrist});
  }
  return worst;
}

namespace detail {

Trajectory make_trajectory(const PlannerSetup& setup, const ArmYawScorer& scorer, const Vec3& start, const Push& push) {
  Trajectory t;
  t.waypoints = {setup.hand_home, start, push.endpoint, start, setup.hand_home};
  const Vec3 contact[2] = {start, push.endpoint};
  double best = -std::numeric_limits<double>::infinity();
  const int steps = std::max(1, setup.hand_yaw_steps);
  for (int a = 0; a < static_cast<int>(setup.arms.size()); ++a) {
    for (int k = 0; k < steps; ++k) {
      const double yaw = steps == 1 ? 0.0 : -0.5 * M_PI + M_PI * k / (steps - 1);
      const double s = scorer.score(setup.arms[a], contact, push, yaw);
      if (s > best) {
        best = s;
        t.arm = a;
        t.hand_yaw = yaw;
      }
    }
  }
  t.arm_score = std::isfinite(best) ? best : 0.0;
  if (best < 0) t.arm = -1;
  return t;
}

}  // namespace detail
}  // namespace pushgn
