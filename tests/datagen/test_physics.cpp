// Physics sanity of the push procedure, and the shortcuts against full simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "datagen/push_simulator.hpp"
#include "datagen/random.hpp"
#include "datagen/sampling.hpp"
#include "dataset/motion.hpp"

namespace pushgn::datagen {
namespace {

ScenePhysics default_physics() {
  GeneratorConfig c;
  ScenePhysics p;
  p.timestep = c.physics.timestep;
  p.friction = c.physics.friction;
  p.density = c.physics.density;
  p.pusher = c.pusher;
  return p;
}

Object upright_box(double x, double y, double yaw, Vec3 size) {
  Object o;
  o.size = size;
  o.position = {x, y, size[2] / 2};
  o.rotation = {std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1};
  return o;
}

Shortcuts shortcuts(bool on) { return {on, on}; }

struct Variant {
  bool shortcuts;
  bool elliptic;
};

class PhysicsSanity : public testing::TestWithParam<Variant> {
 protected:
  ScenePhysics physics() const {
    ScenePhysics p = default_physics();
    p.elliptic_cones = GetParam().elliptic;
    return p;
  }
};

TEST_P(PhysicsSanity, PushThroughTheCentreMovesALoneBoxAlongTheDirection) {
  const ScenePhysics physics = this->physics();
  const double height = physics.pusher.clearance + physics.pusher.height / 2;
  for (double yaw : {0.0, 0.3, 0.7, -2.0, 2.5}) {
    const Vec3 d{std::cos(yaw), std::sin(yaw), 0};
    const Vec3 centre{0.2, -0.1, 0};
    PushSimulator sim({upright_box(centre[0], centre[1], yaw, {0.1, 0.1, 0.1})}, physics, GeneratorConfig{}.settle,
                      shortcuts(GetParam().shortcuts));
    sim.settle();
    std::vector<Object> before, after;
    sim.read_objects(before);
    // Start 10 cm before the box's back face; end with the pusher's centre on the box centre.
    const double back = 0.05 + 0.10 + physics.pusher.depth / 2;
    const Vec3 start{centre[0] - d[0] * back, centre[1] - d[1] * back, height};
    const Vec3 end{centre[0], centre[1], height};
    const PushOutcome out = sim.push(start, end, 0);
    sim.read_objects(after);
    EXPECT_TRUE(out.target_touched);
    const double dx = after[0].position[0] - before[0].position[0], dy = after[0].position[1] - before[0].position[1];
    const double along = dx * d[0] + dy * d[1], across = -dx * d[1] + dy * d[0];
    // The pusher's front face advances 0.05 + 0.015 m past first contact.
    const double pushed = 0.05 + physics.pusher.depth / 2;
    EXPECT_GT(along, pushed - 0.005) << "yaw " << yaw;
    EXPECT_LT(along, pushed + 0.01) << "yaw " << yaw;
    // Pyramidal cones (MuJoCo's default) make friction anisotropic in the world frame, so the box
    // drifts sideways unless the push runs along a symmetry axis of the cone; elliptic ones do not.
    EXPECT_LT(std::abs(across), GetParam().elliptic ? 0.001 : 0.25 * pushed) << "yaw " << yaw;
    EXPECT_LT(data::orientation_change(before[0], after[0]), 2.0 * std::numbers::pi / 180) << "yaw " << yaw;
    EXPECT_LT(std::abs(after[0].position[2] - before[0].position[2]), 0.001);
  }
}

TEST_P(PhysicsSanity, APushThatTouchesNothingMovesNothing) {
  const ScenePhysics physics = this->physics();
  const double height = physics.pusher.clearance + physics.pusher.height / 2;
  PushSimulator sim({upright_box(0, 0, 0.3, {0.1, 0.15, 0.2}), upright_box(0.4, 0.3, -1, {0.05, 0.05, 0.05})}, physics,
                    GeneratorConfig{}.settle, shortcuts(GetParam().shortcuts));
  sim.settle();
  std::vector<Object> before, after;
  sim.read_objects(before);
  // Passes between the boxes, 36 cm of travel.
  const PushOutcome out = sim.push({0.1, 0.35, height}, {0.3, 0.05, height}, 0);
  sim.read_objects(after);
  EXPECT_FALSE(out.target_touched);
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_LT(data::position_change(before[i], after[i]), 0.001) << "object " << i;
    EXPECT_LT(data::orientation_change(before[i], after[i]), 0.001) << "object " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, PhysicsSanity,
                         testing::Values(Variant{false, false}, Variant{true, false}, Variant{false, true},
                                         Variant{true, true}),
                         [](const testing::TestParamInfo<Variant>& info) {
                           return std::string(info.param.shortcuts ? "Shortcuts" : "EveryStep") +
                                  (info.param.elliptic ? "Elliptic" : "Pyramidal");
                         });

// From one state, the same push with and without the shortcuts. Pushes are chaotic (a 0.1 um
// change of the endpoint moves some outcomes by centimetres), so the check is on the typical push:
// most must agree to within 10 um, far below what starting a push before the objects are quiet
// gives (about 1.5 mm median).
TEST(Shortcuts, AgreeWithFullSimulationOnTypicalPushes) {
  GeneratorConfig c;
  std::vector<double> diffs;
  for (std::uint64_t scene = 0; scene < 16; ++scene) {
    std::vector<Object> results[2];
    for (int mode = 0; mode < 2; ++mode) {
      Rng rng(21, scene);
      const ScenePhysics physics = draw_physics(c, rng);
      PushSimulator sim(sample_objects(c.scene, rng), physics, c.settle, shortcuts(false));
      sim.settle();
      std::vector<Object> objects;
      for (int warm = 0; warm < 3; ++warm) {  // identical in both runs: the shortcuts start after them
        sim.read_objects(objects);
        const PlannedPush p = plan_push(objects, physics.pusher, rng);
        sim.push(p.start, p.push.endpoint, p.target);
      }
      sim.set_shortcuts(shortcuts(mode == 1));
      sim.read_objects(objects);
      const PlannedPush p = plan_push(objects, physics.pusher, rng);
      sim.push(p.start, p.push.endpoint, p.target);
      sim.read_objects(results[mode]);
    }
    double worst = 0;
    for (std::size_t i = 0; i < results[0].size(); ++i)
      worst = std::max(worst, data::position_change(results[0][i], results[1][i]));
    diffs.push_back(worst);
  }
  std::sort(diffs.begin(), diffs.end());
  EXPECT_LT(diffs[diffs.size() / 2], 1e-6) << "median difference (m)";
  EXPECT_LT(diffs[diffs.size() * 3 / 4 - 1], 1e-5) << "75th percentile difference (m)";
}

// The same on lying cylinders, whose outline has more points than a box's: the fast-forward's
// free-path test must see all of them, or the pusher skips through the cylinder.
TEST(Shortcuts, AgreeWithFullSimulationOnLyingCylinders) {
  GeneratorConfig c;
  c.scene.min_objects = 1;
  c.scene.max_objects = 2;
  c.scene.cylinders = 1;
  c.scene.lying = 1;
  c.scene.cylinder_height = {0.13, 0.25};  // h >= 2r always: every cylinder lies
  std::vector<double> diffs, travel;
  for (std::uint64_t scene = 0; scene < 12; ++scene) {
    std::vector<Object> before, results[2];
    for (int mode = 0; mode < 2; ++mode) {
      Rng rng(23, scene);
      ScenePhysics physics = draw_physics(c, rng);
      const std::vector<Object> objects = sample_objects(c.scene, rng);
      physics.object_friction.assign(objects.size(), physics.friction);
      physics.object_density.assign(objects.size(), physics.density);
      physics.rolling = physics.torsional = 0.005;
      PushSimulator sim(objects, physics, c.settle, shortcuts(false));
      sim.settle();
      sim.set_shortcuts(shortcuts(mode == 1));
      sim.read_objects(before);
      const PlannedPush p = plan_push(before, physics.pusher, rng);
      sim.push(p.start, p.push.endpoint, p.target);
      sim.read_objects(results[mode]);
      if (mode == 0) travel.push_back(data::position_change(before[p.target], results[0][p.target]));
    }
    double worst = 0;
    for (std::size_t i = 0; i < results[0].size(); ++i)
      worst = std::max(worst, data::position_change(results[0][i], results[1][i]));
    diffs.push_back(worst);
  }
  std::sort(diffs.begin(), diffs.end());
  std::sort(travel.begin(), travel.end());
  EXPECT_GT(travel[travel.size() / 2], 0.01) << "median travel of the pushed cylinder (m): the pusher met it";
  EXPECT_LT(diffs[diffs.size() / 2], 1e-6) << "median difference (m)";
  EXPECT_LT(diffs[diffs.size() * 3 / 4 - 1], 1e-5) << "75th percentile difference (m)";
}

TEST(Shortcuts, SkipMostOfTheWork) {
  GeneratorConfig c;
  c.scene.min_objects = c.scene.max_objects = 4;
  std::uint64_t steps[2] = {0, 0};
  for (int mode = 0; mode < 2; ++mode) {
    Rng rng(5, 0);
    const ScenePhysics physics = draw_physics(c, rng);
    PushSimulator sim(sample_objects(c.scene, rng), physics, c.settle, shortcuts(mode == 1));
    sim.settle();
    std::vector<Object> objects;
    int asleep = 0;
    for (int i = 0; i < 10; ++i) {
      sim.read_objects(objects);
      const PlannedPush p = plan_push(objects, physics.pusher, rng);
      steps[mode] += sim.push(p.start, p.push.endpoint, p.target).steps;
      asleep = std::max(asleep, sim.sleeping());
    }
    if (mode == 1) {
      EXPECT_GT(asleep, 0) << "no box ever fell asleep";
    }
  }
  EXPECT_LT(steps[1], steps[0] * 3 / 4) << "fast-forward skipped little";
}

}  // namespace
}  // namespace pushgn::datagen
