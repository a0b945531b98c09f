// World-frame prediction: symmetries the model must respect whatever its weights.
#include <gtest/gtest.h>

#include "unit/test_support.hpp"

namespace pushgn {
namespace {

Predictor random_predictor() { return Predictor(Model(ModelParams::random(Architecture::paper(), 21))); }

TEST(Predictor, PermutationEquivariance) {
  std::mt19937_64 rng(10);
  Predictor pred = random_predictor();
  const Scene s = test::random_scene(5, rng);
  const Push push = test::random_push(s, rng);
  const int perm[] = {3, 0, 4, 1, 2};
  Scene shuffled;
  for (int i : perm) shuffled.objects.push_back(s.objects[i]);
  std::vector<Scene> a, b;
  pred.predict(s, std::span(&push, 1), a);
  pred.predict(shuffled, std::span(&push, 1), b);
  for (int k = 0; k < 5; ++k) {
    const Object& x = a[0].objects[perm[k]];
    const Object& y = b[0].objects[k];
    EXPECT_EQ(x.name, y.name);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(x.position[i], y.position[i], 1e-5);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(x.rotation[i], y.rotation[i], 1e-5);
  }
}

TEST(Predictor, InvariantUnderRigidMotionOfSceneAndPush) {
  std::mt19937_64 rng(11);
  Predictor pred = random_predictor();
  const Scene s = test::random_scene(4, rng);
  const Push push = test::random_push(s, rng);
  // Rotate everything by yaw 1.1 rad about z and shift horizontally.
  const Frame motion{test::rotation_ypr(1.1, 0, 0), {0.3, -0.7, 0}};
  Scene moved;
  for (const Object& o : s.objects) moved.objects.push_back(from_frame(motion, o));
  const Object d = from_frame({motion.rotation, {0, 0, 0}}, Object{"", push.direction, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, 1, 1}});
  const Object e = from_frame(motion, Object{"", push.endpoint, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, 1, 1}});
  const Push moved_push{d.position, e.position};

  std::vector<Scene> a, b;
  pred.predict(s, std::span(&push, 1), a);
  pred.predict(moved, std::span(&moved_push, 1), b);
  for (int k = 0; k < 4; ++k) {
    const Object expect = from_frame(motion, a[0].objects[k]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(b[0].objects[k].position[i], expect.position[i], 1e-5);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(b[0].objects[k].rotation[i], expect.rotation[i], 1e-5);
  }
}

TEST(Predictor, SingleObjectAndProperRotations) {
  std::mt19937_64 rng(12);
  Predictor pred = random_predictor();
  const Scene s = test::random_scene(1, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 20; ++i) pushes.push_back(test::random_push(s, rng));
  std::vector<Scene> out;
  pred.predict(s, pushes, out);
  ASSERT_EQ(out.size(), 20u);
  for (const Scene& o : out) {
    ASSERT_EQ(o.objects.size(), 1u);
    EXPECT_LT(orthonormality_error(o.objects[0].rotation), 1e-9);
    EXPECT_NEAR(determinant(o.objects[0].rotation), 1.0, 1e-9);
    EXPECT_EQ(o.objects[0].size, s.objects[0].size);
  }
}

TEST(Predictor, ManyScenesMatchOneAtATime) {
  std::mt19937_64 rng(13);
  Predictor pred = random_predictor();
  std::vector<Scene> scenes;
  std::vector<Push> pushes;
  for (int n : {2, 5, 1, 3}) {
    scenes.push_back(test::random_scene(n, rng));
    pushes.push_back(test::random_push(scenes.back(), rng));
  }
  std::vector<Scene> together, alone;
  pred.predict(scenes, pushes, together);
  for (std::size_t g = 0; g < scenes.size(); ++g) {
    pred.predict(scenes[g], std::span(&pushes[g], 1), alone);
    for (std::size_t k = 0; k < scenes[g].objects.size(); ++k) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(together[g].objects[k].position[i], alone[0].objects[k].position[i], 1e-5);
    }
  }
  EXPECT_THROW(pred.predict(std::span(scenes).first(2), pushes, together), Error);
}

TEST(Predictor, RejectsBadScenes) {
  Predictor pred = random_predictor();
  const Push push{{1, 0, 0}, {0, 0, 0.065}};
  std::vector<Scene> out;
  EXPECT_THROW(pred.predict(Scene{}, std::span(&push, 1), out), Error);
  Scene s;
  s.objects.push_back(Object{"a", {0, 0, 0.05}, {1, 0, 0, 0, 2, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
  EXPECT_THROW(pred.predict(s, std::span(&push, 1), out), Error);
}

}  // namespace
}  // namespace pushgn
