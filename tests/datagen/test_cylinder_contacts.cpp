// Cylinder-box and cylinder-cylinder contacts (tools/datagen/cylinder_contacts.cpp): the contact
// function against known geometry, and the end-on pushes of lying cylinders that libccd's contacts
// threw across the table.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "datagen/cylinder_contacts.hpp"
#include "datagen/push_simulator.hpp"
#include "datagen/random.hpp"
#include "datagen/sampling.hpp"
#include "datagen/scene_model.hpp"
#include "dataset/motion.hpp"

namespace pushgn::datagen {
namespace {

// The v4 spec's physics for one object: the generator's defaults, elliptic cones, 5 mm rolling
// and torsional friction.
ScenePhysics cylinder_physics(const GeneratorConfig& c) {
  ScenePhysics physics;
  physics.timestep = c.physics.timestep;
  physics.friction = c.physics.friction;
  physics.density = c.physics.density;
  physics.elliptic_cones = true;
  physics.pusher = c.pusher;
  physics.rolling = physics.torsional = 0.005;
  return physics;
}

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// Two static geoms: geom 0 a cylinder (radius 0.04, half height 0.06) at the origin with Euler
// angles `cyl_euler`, geom 1 `other` (MJCF attributes with its pose).
struct Pair {
  ModelPtr model;
  std::unique_ptr<mjData, DataDeleter> data;
  std::vector<mjContact> contacts;

  Pair(const std::string& cyl_euler, const std::string& other) {
    model = compile_mjcf(
        "<mujoco><compiler angle=\"radian\"/><worldbody>"
        "<geom type=\"cylinder\" size=\"0.04 0.06\" euler=\"" +
        cyl_euler + "\"/><geom " + other + "/></worldbody></mujoco>");
    data.reset(mj_makeData(model.get()));
    mj_kinematics(model.get(), data.get());
    contacts.resize(mjMAXCONPAIR);
    contacts.resize(static_cast<std::size_t>(cylinder_contacts(model.get(), data.get(), contacts.data(), 0, 1, 0)));
  }
};

TEST(CylinderContacts, BoxOnTheEndDiscTouchesItFaceToFace) {
  // The box's bottom face 2 mm below the cylinder's top disc, its centre off the axis by 1 cm.
  const Pair p("0 0 0", "type=\"box\" size=\"0.05 0.05 0.02\" pos=\"0.01 0 0.078\"");
  ASSERT_GE(p.contacts.size(), 3u) << "a face contact needs at least three points to hold the box";
  for (const mjContact& c : p.contacts) {
    EXPECT_NEAR(c.frame[0], 0, 1e-12);
    EXPECT_NEAR(c.frame[1], 0, 1e-12);
    EXPECT_NEAR(c.frame[2], 1, 1e-12) << "normal from the cylinder (g1) to the box (g2)";
    EXPECT_NEAR(c.dist, -0.002, 1e-9);
    EXPECT_NEAR(c.pos[2], 0.059, 1e-9) << "midway between the surfaces";
    EXPECT_LE(std::hypot(c.pos[0], c.pos[1]), 0.04 * 1.004) << "on the disc";
  }
}

TEST(CylinderContacts, BoxAgainstTheSideAlongTheBoxNormal) {
  // A box face 1 mm into the side of a standing cylinder, the cylinder turned about its axis. The
  // contact points are the ends of the prism's facet nearest the box, at depths that differ.
  for (double turn : {0.0, 0.05, 0.1, 0.3, 1.0}) {
    const Pair p("0 0 " + std::to_string(turn), "type=\"box\" size=\"0.02 0.05 0.05\" pos=\"0.059 0 0\"");
    ASSERT_FALSE(p.contacts.empty()) << "turn " << turn;
    double deepest = 0;
    for (const mjContact& c : p.contacts) {
      EXPECT_NEAR(c.frame[0], 1, 1e-12) << "turn " << turn;
      EXPECT_LT(c.dist, 0) << "turn " << turn;
      deepest = std::max(deepest, -c.dist);
    }
    // The prism's support along x: its apothem (0.99838 r) to its vertex radius (1.00322 r).
    EXPECT_GE(deepest, 0.001 - 0.04 * 0.0017) << "turn " << turn;
    EXPECT_LE(deepest, 0.001 + 0.04 * 0.0033) << "turn " << turn;
  }
}

TEST(CylinderContacts, SeparatedGeomsHaveNone) {
  EXPECT_TRUE(Pair("0 0 0", "type=\"box\" size=\"0.05 0.05 0.02\" pos=\"0 0 0.081\"").contacts.empty());
  EXPECT_TRUE(Pair("0 0 0", "type=\"box\" size=\"0.02 0.05 0.05\" pos=\"0.065 0 0\"").contacts.empty());
  EXPECT_TRUE(Pair("0 0 0", "type=\"cylinder\" size=\"0.03 0.05\" pos=\"0.075 0 0\"").contacts.empty());
}

TEST(CylinderContacts, NormalsPointFromTheCylinderToTheOtherGeom) {
  // Overlapping pairs in many relative poses, boxes and cylinders: every normal has a positive
  // component along the line from the cylinder's centre to the other geom's, and depths are bounded
  // by the overlap of the bounding spheres.
  int pairs = 0;
  for (int i = 0; i < 60; ++i) {
    const double a = 0.37 * i, b = 0.91 * i, c = 1.73 * i;
    const double x = 0.07 * std::cos(a), y = 0.07 * std::sin(b), z = 0.05 * std::sin(c);
    const std::string pose = "pos=\"" + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) +
                             "\" euler=\"" + std::to_string(b) + " " + std::to_string(c) + " " + std::to_string(a) +
                             "\"";
    const std::string other =
        i % 2 ? "type=\"box\" size=\"0.03 0.04 0.02\" " + pose : "type=\"cylinder\" size=\"0.03 0.04\" " + pose;
    const Pair p(std::to_string(0.2 * i) + " 0.3 0", other);
    for (const mjContact& con : p.contacts) {
      EXPECT_GT(con.frame[0] * x + con.frame[1] * y + con.frame[2] * z, 0) << "pose " << i;
      EXPECT_LT(con.dist, 1e-12) << "pose " << i;
      EXPECT_GT(con.dist, -0.2) << "pose " << i;
    }
    pairs += !p.contacts.empty();
  }
  EXPECT_GT(pairs, 20) << "most of these poses overlap";
}

TEST(CylinderContacts, AreInstalledForCylinderPairs) {
  install_cylinder_contacts();
  install_cylinder_contacts();  // idempotent
  const ModelPtr model = compile_mjcf(
      "<mujoco><worldbody><geom type=\"cylinder\" size=\"0.04 0.06\"/>"
      "<body pos=\"0 0 0.079\"><freejoint/><geom type=\"box\" size=\"0.05 0.05 0.02\"/></body></worldbody></mujoco>");
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  ASSERT_GE(data->ncon, 3);
  for (int i = 0; i < data->ncon; ++i) EXPECT_NEAR(data->contact[i].frame[2], 1, 1e-12) << "the disc's normal";
}

// A lying cylinder (r = 4.7 cm, h = 19 cm, light) pushed end-on: the pusher's face drives onto
// its end disc. With libccd's contacts the pusher sank into the disc, the normal flipped towards
// the rim and the cylinder was thrown: 0.9-1.5 m of travel for 5 cm of push in these poses.
TEST(CylinderContacts, EndOnPushesOfLyingCylindersMoveThemAsFarAsThePusher) {
  GeneratorConfig c;
  ScenePhysics physics = cylinder_physics(c);
  const double r = 0.047, h = 0.19, height = physics.pusher.clearance + physics.pusher.height / 2;
  double worst = 0;
  for (double density : {100.0, 400.0}) {
    physics.object_friction = {0.6};
    physics.object_density = {density};
    for (int k = 0; k < 12; ++k) {
      const double yaw = 0.53 * k, roll = 1.1 * k, offset = 0.004 * (k % 5) - 0.008, skew = 0.05 * (k % 3);
      Object o;
      o.shape = ShapeKind::cylinder;
      o.size = {2 * r, 2 * r, h};
      o.position = {0, 0, r};
      // Axis along (cos yaw, sin yaw, 0), turned by `roll` about it.
      const Vec3 axis{std::cos(yaw), std::sin(yaw), 0}, side{-std::sin(yaw), std::cos(yaw), 0};
      const Vec3 e1{side[0] * std::cos(roll), side[1] * std::cos(roll), std::sin(roll)};
      const Vec3 e2{-side[0] * std::sin(roll), -side[1] * std::sin(roll), std::cos(roll)};
      o.rotation = {e1[0], e2[0], axis[0], e1[1], e2[1], axis[1], e1[2], e2[2], axis[2]};
      PushSimulator sim({o}, physics, c.settle, {true, true});
      sim.settle(3);
      std::vector<Object> before, after;
      sim.read_objects(before);
      const Vec3 d{std::cos(yaw + skew), std::sin(yaw + skew), 0};
      const Vec3 n{-d[1], d[0], 0};
      // From 10 cm before the end disc to 5 cm past first contact.
      const double back = h / 2 + physics.pusher.depth / 2 + 0.10, front = h / 2 + physics.pusher.depth / 2 - 0.05;
      const Vec3 start{-d[0] * back + n[0] * offset, -d[1] * back + n[1] * offset, height};
      const Vec3 end{-d[0] * front + n[0] * offset, -d[1] * front + n[1] * offset, height};
      sim.push(start, end, 0);
      sim.settle(3);
      sim.read_objects(after);
      const double travel = data::position_change(before[0], after[0]);
      worst = std::max(worst, travel);
      EXPECT_LT(travel, 0.08) << "density " << density << ", pose " << k;
      EXPECT_LT(std::abs(after[0].position[2] - r), 0.002) << "still lying on the table, pose " << k;
    }
  }
  EXPECT_GT(worst, 0.03) << "the pusher reached the cylinders";
}

}  // namespace
}  // namespace pushgn::datagen

namespace pushgn::datagen {
namespace {

// Section 8 of docs/data-spec-v4.md: a lone lying cylinder set rolling at v stops after
// 3 r v^2 / (4 b g) (kinetic energy 3/4 m v^2 against the rolling torque b m g), within 10 %.
TEST(CylinderPhysics, ALyingCylinderRollsAsFarAsRollingFrictionAllows) {
  GeneratorConfig c;
  ScenePhysics physics = cylinder_physics(c);
  physics.object_friction = {0.6};
  physics.object_density = {400};
  const double v = 0.2, g = 9.81;
  for (double r : {0.02, 0.04, 0.06}) {
    Object o;
    o.shape = ShapeKind::cylinder;
    o.size = {2 * r, 2 * r, 0.15};
    const ModelPtr model = compile_mjcf(scene_mjcf({o}, physics));
    std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
    // A quarter turn about x: the axis (body z) along world -y. Rolling without slipping along +x
    // turns about world +y, body -z (a free joint's angular velocity is in the body frame).
    const double h = std::sqrt(0.5);
    const double q[7] = {0, 0, r, h, h, 0, 0};
    std::copy(q, q + 7, data->qpos);
    mj_forward(model.get(), data.get());
    for (int i = 0; i < 100; ++i) mj_step(model.get(), data.get());  // settle onto the table
    const double x0 = data->qpos[0];
    std::fill(data->qvel, data->qvel + 6, 0.0);
    data->qvel[0] = v;
    data->qvel[5] = -v / r;
    int steps = 0;
    while (steps < 5000 && (std::abs(data->qvel[0]) > 1e-4 || steps < 10)) {
      mj_step(model.get(), data.get());
      ++steps;
    }
    const double expected = 3 * r * v * v / (4 * physics.rolling * g);
    EXPECT_NEAR(data->qpos[0] - x0, expected, 0.1 * expected) << "r " << r;
    EXPECT_NEAR(data->qpos[1], 0, 0.001) << "rolls straight, r " << r;
  }
}

// A standing cylinder pushed through its axis slides without tipping: less than 1 degree of tilt.
TEST(CylinderPhysics, AStandingCylinderPushedThroughItsAxisStaysUpright) {
  GeneratorConfig c;
  ScenePhysics physics = cylinder_physics(c);
  physics.object_friction = {0.6};
  physics.object_density = {400};
  const double height = physics.pusher.clearance + physics.pusher.height / 2;
  for (double yaw : {0.0, 0.4, 1.3, 2.9}) {
    for (double r : {0.02, 0.06}) {
      Object o;
      o.shape = ShapeKind::cylinder;
      o.size = {2 * r, 2 * r, 0.12};
      o.position = {0, 0, 0.06};
      o.rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      PushSimulator sim({o}, physics, c.settle, {true, true});
      sim.settle();
      std::vector<Object> before, after;
      sim.read_objects(before);
      const Vec3 d{std::cos(yaw), std::sin(yaw), 0};
      const double back = r + physics.pusher.depth / 2 + 0.10;
      sim.push({-d[0] * back, -d[1] * back, height}, {0, 0, height}, 0);
      sim.read_objects(after);
      EXPECT_GT(data::position_change(before[0], after[0]), 0.03) << "yaw " << yaw << ", r " << r;
      EXPECT_LT(data::tilt_change(before[0], after[0]), std::numbers::pi / 180) << "yaw " << yaw << ", r " << r;
    }
  }
}

// The v4 spec's scenes start with no two objects in contact: MuJoCo finds no object-object contact
// closer than 0.1 mm in sampled scenes (placement keeps the footprints apart; this checks
// the solids, through the contacts the simulation will use).
TEST(CylinderPhysics, SampledScenesStartWithoutOverlaps) {
  GeneratorConfig c;
  c.scene.min_objects = 1;
  c.scene.max_objects = 10;
  c.scene.cylinders = 0.4;
  c.scene.lying = 0.4;
  int cylinders = 0;
  // Section 8 gates on 1,000 scenes (passed 2026-12-25 at a6e0f1f+); CI runs the first 200 (about 40 ms each).
  for (std::uint64_t scene = 0; scene < 200; ++scene) {
    Rng rng(41, scene);
    ScenePhysics physics = draw_physics(c, rng);
    const std::vector<Object> objects = sample_objects(c.scene, rng);
    physics.object_friction.assign(objects.size(), physics.friction);
    physics.object_density.assign(objects.size(), physics.density);
    const ModelPtr model = compile_mjcf(scene_mjcf(objects, physics));
    std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Object& o = objects[i];
      cylinders += o.shape == ShapeKind::cylinder;
      mjtNum* q = data->qpos + 7 * i;
      std::copy(o.position.begin(), o.position.end(), q);
      mju_mat2Quat(q + 3, o.rotation.data());
    }
    mj_forward(model.get(), data.get());
    for (int k = 0; k < data->ncon; ++k) {
      const mjContact& con = data->contact[k];
      if (con.geom1 == 0 || con.geom2 == 0) continue;  // the table
      EXPECT_GT(con.dist, -1e-4) << "scene " << scene << ", geoms " << con.geom1 << " and " << con.geom2;
    }
  }
  EXPECT_GT(cylinders, 200) << "the scenes hold cylinders";
}

}  // namespace
}  // namespace pushgn::datagen
