// Bullet's version of one generated push (see bullet_push.hpp).
#include "bullet_push.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>
#include <vector>

#include "planner/mujoco_outcome.hpp"
#include "pushgn/planner.hpp"
#include "pushgn/shape.hpp"

namespace pushgn::bench {
namespace {

// Collision groups: the table meets boxes only, the pusher boxes only, boxes everything.
constexpr int kTable = 1, kPusher = 2, kBox = 4;
constexpr int kSolverIterations = 50;  // Bullet's default is 10; more for resting stacks

btTransform transform_of(const Vec3& p, const Mat3& r) {
  const btMatrix3x3 basis(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);  // row-major, as Mat3
  return btTransform(basis, btVector3(p[0], p[1], p[2]));
}

// A world of its own per push: Bullet's objects, owned here, freed in reverse order.
class World {
 public:
  explicit World(double friction)
      : dispatcher_(&collision_), world_(&dispatcher_, &broadphase_, &solver_, &collision_), mu_(std::sqrt(friction)) {
    world_.setGravity(btVector3(0, 0, -9.81));
    world_.getSolverInfo().m_numIterations = kSolverIterations;
    add(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0), 0, btTransform::getIdentity(), kTable, kBox);
  }
  ~World() {
    for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it) {
      if ((*it)->isInWorld()) world_.removeRigidBody(it->get());
    }
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // A body of `shape` (mass 0: static, or kinematic when `kinematic`) at `pose`, in `group`,
  // meeting `mask`. Flags are set before the body joins the world, as Bullet expects.
  btRigidBody* add(std::unique_ptr<btCollisionShape> shape, double mass, const btTransform& pose, int group, int mask,
                   bool kinematic = false) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    states_.push_back(std::make_unique<btDefaultMotionState>(pose));
    btRigidBody::btRigidBodyConstructionInfo info(mass, states_.back().get(), shape.get(), inertia);
    info.m_friction = mu_;
    info.m_restitution = 0;
    info.m_rollingFriction = 0;
    info.m_spinningFriction = 0;
    shapes_.push_back(std::move(shape));
    bodies_.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody* body = bodies_.back().get();
    if (kinematic) body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    world_.addRigidBody(body, group, mask);
    return body;
  }

  void step(double dt) { world_.stepSimulation(dt, 0); }  // exactly one step of dt
  void remove(btRigidBody* body) { world_.removeRigidBody(body); }

 private:
  btDefaultCollisionConfiguration collision_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  double mu_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> states_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
};

// Steps the world and keeps the generator's rest count: consecutive steps with every box below
// the rest speeds, counted through the push and the settling alike (PushSimulator's rest_run_).
class Stepper {
 public:
  Stepper(World& world, const std::vector<btRigidBody*>& boxes, const datagen::SettleParams& settle, double dt)
      : world_(world), boxes_(boxes), settle_(settle), dt_(dt) {}

  void step() {
    world_.step(dt_);
    bool all = true;
    for (const btRigidBody* b : boxes_) {
      all = all && b->getLinearVelocity().length() < settle_.rest_linear &&
            b->getAngularVelocity().length() < settle_.rest_angular;
    }
    rest_ = all ? rest_ + 1 : 0;
  }

  // Steps until the boxes have rested for settle.rest_steps steps in a row (maybe none) or
  // settle.max_time has passed (PushSimulator::settle).
  void settle() {
    const long long most = std::llround(settle_.max_time / dt_);
    for (long long k = 0; rest_ < settle_.rest_steps && k < most; ++k) step();
  }

 private:
  World& world_;
  const std::vector<btRigidBody*>& boxes_;
  const datagen::SettleParams& settle_;
  double dt_;
  int rest_ = 0;
};

// Bullet's collision shape of an object's shape (pushgn/shape.hpp).
std::unique_ptr<btCollisionShape> bullet_shape(const Object& o) {
  switch (o.shape) {
    case ShapeKind::box:
      return std::make_unique<btBoxShape>(btVector3(o.size[0] / 2, o.size[1] / 2, o.size[2] / 2));
    case ShapeKind::cylinder:  // its axis the object's z, as Object::size says
      return std::make_unique<btCylinderShapeZ>(btVector3(o.size[0] / 2, o.size[1] / 2, o.size[2] / 2));
  }
  throw Error("Bullet: an object of unknown shape");
}

}  // namespace

Scene bullet_push(const Scene& scene, const Push& push, const datagen::ScenePhysics& physics,
                  const datagen::SettleParams& settle) {
  const double dt = physics.timestep;
  World world(physics.friction);
  std::vector<btRigidBody*> boxes;
  for (const Object& o : scene.objects) {
    boxes.push_back(world.add(bullet_shape(o), physics.density * volume(o), transform_of(o.position, o.rotation), kBox,
                              kTable | kPusher | kBox));
  }
  Stepper stepper(world, boxes, settle, dt);
  stepper.settle();

  // The pusher's straight path in the plane at the start's height, its x axis along the path, its
  // position after k steps a function of k alone (PushSimulator::push).
  const Pusher pusher = physics.pusher;
  const Vec3 start = push_start(scene.objects[cli::push_target(scene, push)], push, pusher);
  const double dx = push.endpoint[0] - start[0], dy = push.endpoint[1] - start[1];
  const double length = std::hypot(dx, dy);
  const Vec3 d = length > 0 ? Vec3{dx / length, dy / length, 0} : Vec3{1, 0, 0};
  const double step_length = physics.pusher.speed * dt;
  const auto path_steps = static_cast<long long>(std::ceil(length / step_length));
  const Mat3 yaw{d[0], -d[1], 0, d[1], d[0], 0, 0, 0, 1};
  btRigidBody* tool =
      world.add(std::make_unique<btBoxShape>(btVector3(pusher.depth / 2, pusher.width / 2, pusher.height / 2)), 0,
                transform_of(start, yaw), kPusher, kBox, true);
  for (long long k = 1; k <= path_steps; ++k) {
    const double along = std::min(static_cast<double>(k) * step_length, length);
    tool->getMotionState()->setWorldTransform(
        transform_of({start[0] + d[0] * along, start[1] + d[1] * along, start[2]}, yaw));
    stepper.step();
  }
  world.remove(tool);
  stepper.settle();

  Scene out = scene;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const btTransform& t = boxes[i]->getWorldTransform();
    const btVector3& p = t.getOrigin();
    const btMatrix3x3& r = t.getBasis();
    out.objects[i].position = {p.x(), p.y(), p.z()};
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) out.objects[i].rotation[3 * row + col] = r[row][col];
    }
    out.objects[i].rotation = nearest_rotation(out.objects[i].rotation);
  }
  return out;
}

}  // namespace pushgn::bench
