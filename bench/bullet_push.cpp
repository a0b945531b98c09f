// Bullet's version of one generated push (see bullet_push.hpp).
#include "bullet_push.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>
#include <vector>

#include "planner/mujoco_outcome.hpp"
#include "pushgn/planner.hpp"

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

  // A body of `shape` (mass 0: static or kinematic) at `pose`, in `group`, meeting `mask`.
  btRigidBody* add(std::unique_ptr<btCollisionShape> shape, double mass, const btTransform& pose, int group, int mask) {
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

// Steps until every box has rested for settle.rest_steps consecutive steps or settle.max_time
// has passed (the generator's rule).
void settle_boxes(World& world, const std::vector<btRigidBody*>& boxes, const datagen::SettleParams& settle,
                  double dt) {
  int rest = 0;
  for (double t = 0; t < settle.max_time && rest < settle.rest_steps; t += dt) {
    world.step(dt);
    bool all = true;
    for (const btRigidBody* b : boxes) {
      all = all && b->getLinearVelocity().length() < settle.rest_linear &&
            b->getAngularVelocity().length() < settle.rest_angular;
    }
    rest = all ? rest + 1 : 0;
  }
}

}  // namespace

Scene bullet_push(const Scene& scene, const Push& push, const datagen::ScenePhysics& physics,
                  const datagen::SettleParams& settle) {
  const double dt = physics.timestep;
  World world(physics.friction);
  std::vector<btRigidBody*> boxes;
  for (const Object& o : scene.objects) {
    const Vec3& s = o.size;
    boxes.push_back(world.add(std::make_unique<btBoxShape>(btVector3(s[0] / 2, s[1] / 2, s[2] / 2)),
                              physics.density * s[0] * s[1] * s[2], transform_of(o.position, o.rotation), kBox,
                              kTable | kPusher | kBox));
  }
  settle_boxes(world, boxes, settle, dt);

  // The pusher's straight path, its x axis along d: where it is after k steps is a function of k.
  const Pusher pusher = cli::planner_pusher(physics.pusher);
  const Vec3 start = push_start(scene.objects[cli::push_target(scene, push)], push, pusher);
  const Vec3& end = push.endpoint;
  const double length = std::hypot(end[0] - start[0], end[1] - start[1], end[2] - start[2]);
  const Vec3& d = push.direction;
  const Mat3 yaw{d[0], -d[1], 0, d[1], d[0], 0, 0, 0, 1};
  btRigidBody* tool =
      world.add(std::make_unique<btBoxShape>(btVector3(pusher.length / 2, pusher.width / 2, pusher.height / 2)), 0,
                transform_of(start, yaw), kPusher, kBox);
  tool->setCollisionFlags(tool->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  for (long long k = 1;; ++k) {
    const double along = std::min(length, physics.pusher.speed * dt * static_cast<double>(k));
    const double f = length > 0 ? along / length : 1;
    const Vec3 at{start[0] + f * (end[0] - start[0]), start[1] + f * (end[1] - start[1]),
                  start[2] + f * (end[2] - start[2])};
    tool->getMotionState()->setWorldTransform(transform_of(at, yaw));
    world.step(dt);
    if (along >= length) break;
  }
  world.remove(tool);
  settle_boxes(world, boxes, settle, dt);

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
