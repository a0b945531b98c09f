// The push procedure on one MuJoCo model/data pair (docs/datagen.md, "Physics" and "Speed").
#include "datagen/push_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "datagen/planar.hpp"

namespace pushgn::datagen {
namespace {

constexpr double kParkedHeight = 10.0;  // m above the table: the withdrawn pusher touches nothing
// The pusher is fast-forwarded only to where its front face is still this far (m) from every
// object in its path widened by the same amount, so the first contact is always simulated.
// Objects there are at rest and the test is exact on their outlines, so a few steps suffice.
constexpr double kFastForwardMargin = 0.002;
// A sleeping box wakes when anything awake comes within this gap (m) of its bounding sphere,
// plus kWakeSteps steps of travel at the speed of both, long before a contact can form.
constexpr double kWakeGap = 0.005;
constexpr double kWakeSteps = 4;
// Both shortcuts wait until objects are quiet, far below the rest thresholds that end settling:
// a box that just met those is still sinking into or rising out of its soft contacts by some
// 10 um, and pushes that start from such a state end up millimetres apart.
constexpr double kQuietLinear = 1e-5;   // m/s
constexpr double kQuietAngular = 1e-4;  // rad/s

// MuJoCo reports warnings through a global callback that prints; the generator reads
// mjData::warning instead and fails the scene with a message of its own.
void silence_mujoco_warnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = [](const char*) {}; });
}

std::array<mjtNum, 4> yaw_quat(double yaw) { return {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}; }

double norm3(const mjtNum* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

double distance3(const mjtNum* a, const mjtNum* b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

}  // namespace

PushSimulator::PushSimulator(const std::vector<Object>& boxes, const ScenePhysics& physics, const SettleParams& settle,
                             const Shortcuts& shortcuts, const std::vector<Object>& fixtures)
    : physics_(physics), settle_(settle), shortcuts_(shortcuts) {
  silence_mujoco_warnings();
  model_ = compile_mjcf(scene_mjcf(boxes, physics_, fixtures));
  data_ = mj_makeData(model_.get());
  if (!data_) throw Error("MuJoCo: cannot allocate the simulation data");
  pusher_geom_ = static_cast<int>(boxes.size()) + 1;
  const PusherParams& p = physics_.pusher;
  pusher_radius_ = std::hypot(p.depth, p.width, p.height) / 2;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const int body = static_cast<int>(i) + 1;
    Box b;
    b.shape = boxes[i].shape;
    b.size = boxes[i].size;
    b.radius = bounding_radius(boxes[i]);
    b.qpos = model_->jnt_qposadr[model_->body_jntadr[body]];
    b.dof = model_->jnt_dofadr[model_->body_jntadr[body]];
    b.geom = body;
    mjtNum* q = data_->qpos + b.qpos;
    for (int k = 0; k < 3; ++k) q[k] = boxes[i].position[k];
    mju_mat2Quat(q + 3, boxes[i].rotation.data());
    boxes_.push_back(b);
  }
  moving_.resize(boxes_.size());
  data_->mocap_pos[2] = kParkedHeight;
  mj_forward(model_.get(), data_);
}

PushSimulator::~PushSimulator() { mj_deleteData(data_); }

int PushSimulator::sleeping() const {
  return static_cast<int>(std::count_if(boxes_.begin(), boxes_.end(), [](const Box& b) { return b.asleep; }));
}

void PushSimulator::set_shortcuts(const Shortcuts& shortcuts) {
  shortcuts_ = shortcuts;
  if (shortcuts_.sleep) return;
  for (Box& b : boxes_) {
    if (b.asleep) set_asleep(b, false);
  }
}

PushSimulator::State PushSimulator::save() const {
  const mjModel& m = *model_;
  auto copy = [](const mjtNum* p, int n) { return std::vector<mjtNum>(p, p + n); };
  State s;
  s.time = data_->time;
  s.qpos = copy(data_->qpos, m.nq);
  s.qvel = copy(data_->qvel, m.nv);
  s.qacc_warmstart = copy(data_->qacc_warmstart, m.nv);
  s.mocap_pos = copy(data_->mocap_pos, 3 * m.nmocap);
  s.mocap_quat = copy(data_->mocap_quat, 4 * m.nmocap);
  std::copy(std::begin(data_->warning), std::end(data_->warning), s.warning.begin());
  s.boxes = boxes_;
  s.rest_run = rest_run_;
  s.quiet_run = quiet_run_;
  return s;
}

void PushSimulator::restore(const State& s) {
  if (s.boxes.size() != boxes_.size() || s.qpos.size() != static_cast<std::size_t>(model_->nq))
    throw Error("simulator: a state of another scene");
  data_->time = s.time;
  std::copy(s.qpos.begin(), s.qpos.end(), data_->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), data_->qvel);
  std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), data_->qacc_warmstart);
  std::copy(s.mocap_pos.begin(), s.mocap_pos.end(), data_->mocap_pos);
  std::copy(s.mocap_quat.begin(), s.mocap_quat.end(), data_->mocap_quat);
  std::copy(s.warning.begin(), s.warning.end(), std::begin(data_->warning));
  boxes_ = s.boxes;
  for (const Box& b : boxes_) set_collides(b);
  rest_run_ = s.rest_run;
  quiet_run_ = s.quiet_run;
  // Reset by every push before use; cleared here so that a state is the whole story.
  pusher_moving_ = pusher_in_contact_ = path_blocked_ = touched_ = false;
  touched_geom_ = -1;
}

void PushSimulator::set_collides(const Box& b) {
  // Without collision bits a sleeping box has no contacts, so it adds no rows to the constraint solver.
  model_->geom_contype[b.geom] = model_->geom_conaffinity[b.geom] = b.asleep ? 0 : kBoxBits;
}

void PushSimulator::set_asleep(Box& b, bool asleep) {
  b.asleep = asleep;
  set_collides(b);
  if (asleep) std::copy(data_->qpos + b.qpos, data_->qpos + b.qpos + 7, b.held.begin());
  std::fill(data_->qvel + b.dof, data_->qvel + b.dof + 6, 0.0);
}

void PushSimulator::update_sleep() {
  const double dt = physics_.timestep;
  auto speed = [&](const Box& b) { return b.asleep ? 0.0 : norm3(data_->qvel + b.dof); };
  auto near = [&](const mjtNum* a, double ra, double va, const mjtNum* b, double rb, double vb) {
    return distance3(a, b) < ra + rb + kWakeGap + kWakeSteps * (va + vb) * dt;
  };
  // Awake boxes still moving, and the moving pusher, keep everything near them awake; resting boxes
  // near only other resting ones may fall asleep together.
  std::vector<char>& moving = moving_;
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    moving[i] = !boxes_[i].asleep && boxes_[i].quiet_run < settle_.rest_steps;
  bool changed = true;
  while (changed) {  // waking one box can wake its neighbours
    changed = false;
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      Box& b = boxes_[i];
      if (moving[i]) continue;
      const mjtNum* c = data_->qpos + b.qpos;
      bool keep_awake = pusher_moving_ && near(c, b.radius, 0, data_->mocap_pos, pusher_radius_, physics_.pusher.speed);
      for (std::size_t j = 0; j < boxes_.size() && !keep_awake; ++j) {
        keep_awake =
            moving[j] && near(c, b.radius, 0, data_->qpos + boxes_[j].qpos, boxes_[j].radius, speed(boxes_[j]));
      }
      if (keep_awake) {
        if (b.asleep) {
          set_asleep(b, false);
          b.quiet_run = 0;
        }
        moving[i] = 1;  // awake near motion: it may be hit, so its neighbours stay awake too
        changed = true;
      }
    }
  }
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (!moving[i] && !boxes_[i].asleep) set_asleep(boxes_[i], true);
  }
}

void PushSimulator::step() {
  mj_step(model_.get(), data_);
  for (int w : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
    if (data_->warning[w].number > 0) {
      throw Error("MuJoCo simulation failed (warning " + std::to_string(w) + ": " +
                  (w == mjWARN_CONTACTFULL || w == mjWARN_CNSTRFULL ? "contact buffer full" : "unstable state") + ")");
    }
  }
  bool all_rest = true, all_quiet = true;
  for (Box& b : boxes_) {
    if (b.asleep) {  // undo the free fall of a box without contacts
      std::copy(b.held.begin(), b.held.end(), data_->qpos + b.qpos);
      std::fill(data_->qvel + b.dof, data_->qvel + b.dof + 6, 0.0);
      continue;
    }
    const double v = norm3(data_->qvel + b.dof), w = norm3(data_->qvel + b.dof + 3);
    const bool quiet = v < kQuietLinear && w < kQuietAngular;
    b.quiet_run = quiet ? b.quiet_run + 1 : 0;
    all_rest = all_rest && v < settle_.rest_linear && w < settle_.rest_angular;
    all_quiet = all_quiet && quiet;
  }
  rest_run_ = all_rest ? rest_run_ + 1 : 0;
  quiet_run_ = all_quiet ? quiet_run_ + 1 : 0;
  if (quiet_run_ == 0) path_blocked_ = false;
  if (shortcuts_.sleep) update_sleep();
  pusher_in_contact_ = false;
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    if (con.geom1 != pusher_geom_ && con.geom2 != pusher_geom_) continue;
    pusher_in_contact_ = true;
    path_blocked_ = false;
    if (con.geom1 == touched_geom_ || con.geom2 == touched_geom_) touched_ = true;
  }
}

std::uint32_t PushSimulator::settle() { return settle(settle_.max_time); }

bool PushSimulator::at_rest() const { return rest_run_ >= settle_.rest_steps; }

std::uint32_t PushSimulator::settle(double max_time) {
  const auto max_steps = static_cast<std::uint32_t>(std::llround(max_time / physics_.timestep));
  std::uint32_t steps = 0;
  while (rest_run_ < settle_.rest_steps && steps < max_steps) {
    step();
    ++steps;
  }
  return steps;
}

double PushSimulator::free_travel(const Vec3& start, const Vec3& d, double along) {
  const double front = along + physics_.pusher.depth / 2, back = along - physics_.pusher.depth / 2;
  const double half_width = physics_.pusher.width / 2 + kFastForwardMargin;
  double free = std::numeric_limits<double>::infinity();
  read_objects(scratch_);
  for (const Object& o : scratch_) {
    const TableOutline outline = table_outline(o);
    const auto extent = strip_extent(outline.view(), {start[0], start[1]}, {d[0], d[1]}, half_width);
    if (!extent || extent->hi < back - kFastForwardMargin) continue;  // off the path or behind the pusher
    free = std::min(free, extent->lo - front);
  }
  return free - kFastForwardMargin;
}

PushOutcome PushSimulator::push(const Vec3& start, const Vec3& end, std::uint32_t target) {
  const double dx = end[0] - start[0], dy = end[1] - start[1];
  const double length = std::hypot(dx, dy);
  const Vec3 d = length > 0 ? Vec3{dx / length, dy / length, 0} : Vec3{1, 0, 0};
  const double step_length = physics_.pusher.speed * physics_.timestep;
  const auto path_steps = static_cast<std::int64_t>(std::ceil(length / step_length));
  const auto q = yaw_quat(std::atan2(d[1], d[0]));
  std::copy(q.begin(), q.end(), data_->mocap_quat);
  touched_geom_ = static_cast<int>(target) + 1;
  touched_ = false;
  pusher_in_contact_ = false;
  path_blocked_ = false;
  pusher_moving_ = true;

  PushOutcome out;
  // The pusher's position is a function of the step index k alone, so skipping steps in free
  // flight leaves its trajectory on the same time grid as a fully simulated push.
  for (std::int64_t k = 0; k < path_steps;) {
    if (shortcuts_.fast_forward && quiet_run_ >= settle_.rest_steps && !pusher_in_contact_ && !path_blocked_) {
      const double free = free_travel(start, d, static_cast<double>(k) * step_length);
      path_blocked_ = free < step_length;
      if (!path_blocked_) {
        k = free == std::numeric_limits<double>::infinity()
                ? path_steps
                : std::min(path_steps, k + static_cast<std::int64_t>(std::floor(free / step_length)));
        if (k == path_steps) break;
      }
    }
    ++k;
    const double along = std::min(static_cast<double>(k) * step_length, length);
    data_->mocap_pos[0] = start[0] + d[0] * along;
    data_->mocap_pos[1] = start[1] + d[1] * along;
    data_->mocap_pos[2] = start[2];
    step();
    ++out.steps;
  }
  // Withdraw: lifting the pusher out of reach in one step cannot drag anything along.
  data_->mocap_pos[0] = data_->mocap_pos[1] = 0;
  data_->mocap_pos[2] = kParkedHeight;
  pusher_moving_ = false;
  pusher_in_contact_ = false;
  out.target_touched = touched_;
  touched_geom_ = -1;
  out.settle_steps = settle();
  out.steps += out.settle_steps;
  out.settled = at_rest();
  return out;
}

void PushSimulator::read_objects(std::vector<Object>& out) const {
  out.resize(boxes_.size());
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const mjtNum* q = data_->qpos + boxes_[i].qpos;
    mjtNum quat[4] = {q[3], q[4], q[5], q[6]};
    mju_normalize4(quat);
    Object& o = out[i];
    o.name.clear();
    o.position = {q[0], q[1], q[2]};
    mju_quat2Mat(o.rotation.data(), quat);
    o.size = boxes_[i].size;
    o.shape = boxes_[i].shape;
  }
}

void PushSimulator::read_motion(std::vector<ObjectMotion>& out) const {
  out.resize(boxes_.size());
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    const mjtNum* v = data_->qvel + b.dof;
    ObjectMotion& m = out[i];
    // A free joint's angular velocity is in the body frame: turned into the world frame here.
    const mjtNum* q = data_->qpos + b.qpos;
    mjtNum quat[4] = {q[3], q[4], q[5], q[6]};
    mju_normalize4(quat);
    mjtNum r[9];
    mju_quat2Mat(r, quat);
    m.linear = {v[0], v[1], v[2]};
    for (int k = 0; k < 3; ++k) m.angular[k] = r[3 * k] * v[3] + r[3 * k + 1] * v[4] + r[3 * k + 2] * v[5];
    m.at_rest = b.asleep || (norm3(v) < settle_.rest_linear && norm3(v + 3) < settle_.rest_angular);
  }
}

double PushSimulator::mass(std::size_t i) const { return model_->body_mass[i + 1]; }

}  // namespace pushgn::datagen
