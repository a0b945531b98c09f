// pushgn-bench-bullet's second engine: the generator's push procedure in Bullet agrees with
// MuJoCo's where the physics is simple, and leaves alone what the pusher does not touch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "bullet_push.hpp"
#include "planner/mujoco_outcome.hpp"
#include "planner/planner_test_support.hpp"

namespace pushgn {
namespace {

using test::box;

datagen::GeneratorConfig config() { return {}; }

datagen::ScenePhysics physics(double friction) {
  datagen::ScenePhysics p = cli::fixed_physics(config());
  p.friction = friction;
  return p;
}

double yaw_deg(const Object& o) { return std::atan2(o.rotation[3], o.rotation[0]) * 180 / M_PI; }

// A centred push slides a 10 cm box straight along d as rigid bodies would: the pusher's front face
// stops 1.5 cm past the centre (box centre at 6.5 cm), and the box slides on by v^2 / (2 mu g)
// after the pusher leaves (5.1 mm at friction 0.4, 2.3 mm at 0.9). MuJoCo's soft contacts give a
// few millimetres less (6.3 cm at both), the kind of difference the check measures.
TEST(BulletPush, ACentredPushSlidesTheBoxAsRigidBodiesWould) {
  const Scene scene = {{box("a", 0, 0, 0.1, 0.1, 0.1)}};
  const Push push{{1, 0, 0}, {0, 0, 0.065}};
  double travelled[2] = {};
  for (int i = 0; i < 2; ++i) {
    const double mu = i == 0 ? 0.4 : 0.9;
    const Scene bullet = bench::bullet_push(scene, push, physics(mu), config().settle);
    const Scene mujoco =
        cli::MujocoOutcomeModel(physics(mu), config().settle, config().shortcuts).simulate(scene, push);
    const Object& b = bullet.objects[0];
    SCOPED_TRACE(::testing::Message() << "friction " << mu << ": Bullet x " << b.position[0] << ", MuJoCo x "
                                      << mujoco.objects[0].position[0]);
    const double slide = 0.2 * 0.2 / (2 * mu * 9.81);
    EXPECT_NEAR(b.position[0], 0.065 + slide, 0.002);
    EXPECT_NEAR(b.position[0], mujoco.objects[0].position[0], 0.01);
    EXPECT_NEAR(b.position[1], 0.0, 0.002);
    EXPECT_NEAR(b.position[2], 0.05, 0.002);  // still on its base
    EXPECT_NEAR(yaw_deg(b), 0.0, 1.0);
    EXPECT_EQ(b.name, "a");
    travelled[i] = b.position[0];
  }
  EXPECT_GT(travelled[0], travelled[1] + 0.001) << "friction 0.4 should let the box slide further than 0.9";
}

// A push beside the boxes moves nothing; the same inputs give the same bytes.
TEST(BulletPush, UntouchedBoxesStayAndRunsRepeat) {
  const Scene scene = {{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.5, 0.5, 0.08, 0.12, 0.06)}};
  const Push beside{{0, 1, 0}, {0.5, 0.5, 0.065}};  // pushes b; a is 0.7 m away
  const Scene one = bench::bullet_push(scene, beside, physics(0.6), config().settle);
  const Scene two = bench::bullet_push(scene, beside, physics(0.6), config().settle);
  EXPECT_LT(std::hypot(one.objects[0].position[0], one.objects[0].position[1]), 1e-3);
  EXPECT_GT(one.objects[1].position[1], 0.52);  // b was pushed along +y
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(std::memcmp(one.objects[i].position.data(), two.objects[i].position.data(), sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(one.objects[i].rotation.data(), two.objects[i].rotation.data(), sizeof(Mat3)), 0);
  }
}

}  // namespace
}  // namespace pushgn
