// One scene in MuJoCo: settle it, execute straight pushes with the mocap pusher, read the poses.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <vector>

#include "datagen/config.hpp"
#include "datagen/scene_model.hpp"
#include "pushgn/types.hpp"

namespace pushgn::datagen {

struct PushOutcome {
  std::uint32_t steps = 0;         // simulation steps computed (pushing and settling)
  std::uint32_t settle_steps = 0;  // of which after the pusher was withdrawn
  bool target_touched = false;     // a pusher-target contact occurred
  bool settled = true;             // the scene came to rest within the settling time
};

// An object's motion now, world frame.
struct ObjectMotion {
  Vec3 linear{};        // centre velocity (m/s)
  Vec3 angular{};       // rad/s
  bool at_rest = true;  // below the rest thresholds (or asleep)
};

class PushSimulator {
 public:
  // Builds the scene from `boxes` (positions, rotations, sizes), the pusher parked out of reach,
  // and static `fixtures` (boxes that never move; scene_mjcf) beside them.
  PushSimulator(const std::vector<Object>& boxes, const ScenePhysics& physics, const SettleParams& settle,
                const Shortcuts& shortcuts, const std::vector<Object>& fixtures = {});
  ~PushSimulator();
  PushSimulator(const PushSimulator&) = delete;
  PushSimulator& operator=(const PushSimulator&) = delete;

  // Steps until every object has rested for settle.rest_steps consecutive steps, or settle.max_time
  // has passed; returns the steps taken.
  std::uint32_t settle();
  // The same with another time limit (s).
  std::uint32_t settle(double max_time);
  // Whether every object has rested for settle.rest_steps consecutive steps.
  bool at_rest() const;

  // Moves the pusher (centre at pusher height) at the pusher speed in a straight line from `start`
  // to `end`, removes it, and settles. Touches of object `target` are reported.
  PushOutcome push(const Vec3& start, const Vec3& end, std::uint32_t target);

  // The objects' current world poses (shapes and sizes unchanged), in construction order.
  void read_objects(std::vector<Object>& out) const;
  // The objects' current velocities, in construction order.
  void read_motion(std::vector<ObjectMotion>& out) const;
  // Object i's mass as MuJoCo computed it from its shape and density (kg).
  double mass(std::size_t i) const;

  // How many boxes are asleep (held still, outside the solver) now.
  int sleeping() const;

  // Changes the shortcuts between pushes (waking every box if sleep is turned off), so that a
  // scene can be continued with and without them from one state.
  void set_shortcuts(const Shortcuts& shortcuts);

  // Everything the next steps depend on: MuJoCo's state (time, poses, velocities, warm start,
  // pusher, warnings) and the rest, sleep and fast-forward bookkeeping. restore() returns the
  // simulator exactly to a saved state, so many pushes can start from one settled scene without
  // building it again (a 10-box scene's MuJoCo data is tens of MB, zeroed on every build).
  struct State;
  State save() const;
  void restore(const State& state);

 private:
  struct Box {
    ShapeKind shape = ShapeKind::box;
    Vec3 size{};
    double radius = 0;  // bounding sphere
    int qpos = 0, dof = 0, geom = 0;
    int quiet_run = 0;  // consecutive steps below the quiet thresholds
    bool asleep = false;
    std::array<mjtNum, 7> held{};  // pose while asleep
  };

 public:
  struct State {
    mjtNum time = 0;
    std::vector<mjtNum> qpos, qvel, qacc_warmstart, mocap_pos, mocap_quat;
    std::array<mjWarningStat, mjNWARNING> warning{};
    std::vector<Box> boxes;
    int rest_run = 0, quiet_run = 0;
  };

 private:
  void step();  // one mj_step, then sleep, rest and contact bookkeeping
  void update_sleep();
  void set_asleep(Box& box, bool asleep);
  void set_collides(const Box& box);  // the box's collision bits as its sleep flag says
  // How far the pusher, at `along` on its path from `start` in `direction`, can move before it comes
  // within the fast-forward margin of any object (infinity if nothing is ahead).
  double free_travel(const Vec3& start, const Vec3& direction, double along);

  ScenePhysics physics_;
  SettleParams settle_;
  Shortcuts shortcuts_;
  std::vector<Box> boxes_;
  ModelPtr model_;
  mjData* data_ = nullptr;
  int pusher_geom_ = -1;
  double pusher_radius_ = 0;
  bool pusher_moving_ = false;
  int rest_run_ = 0;   // consecutive steps with every object at rest (ends settling)
  int quiet_run_ = 0;  // consecutive steps with every object quiet (allows fast-forward)
  bool pusher_in_contact_ = false;
  // Set when a free-path check found no room to skip; while everything stays quiet and untouched
  // the room only shrinks, so the check is not repeated until that changes.
  bool path_blocked_ = false;
  int touched_geom_ = -1;  // geom whose pusher contact is being watched
  bool touched_ = false;
  std::vector<Object> scratch_;  // poses for free_travel, kept to avoid allocating per step
  std::vector<char> moving_;     // per box, for update_sleep
};

}  // namespace pushgn::datagen
