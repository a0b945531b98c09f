// Push frame transforms and rotation projection.
#include <gtest/gtest.h>

#include "pushgn/geometry.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

TEST(Geometry, PushFrameAxes) {
  const Frame f = push_frame({{0, 2, 0}, {1, 2, 0.065}});  // non-unit d is normalised
  // x axis (first column) = d, z axis = up, y = z x d = (-1, 0, 0).
  EXPECT_DOUBLE_EQ(f.rotation[0], 0);
  EXPECT_DOUBLE_EQ(f.rotation[3], 1);
  EXPECT_DOUBLE_EQ(f.rotation[1], -1);
  EXPECT_DOUBLE_EQ(f.rotation[8], 1);
  EXPECT_DOUBLE_EQ(determinant(f.rotation), 1);
}

TEST(Geometry, ObjectAtEndpointIsAtOrigin) {
  const Push p{{std::cos(0.3), std::sin(0.3), 0}, {0.4, -0.2, 0.065}};
  Object o;
  o.position = {0.4 + std::cos(0.3) * 0.1, -0.2 + std::sin(0.3) * 0.1, 0.065};
  o.size = {0.1, 0.1, 0.1};
  const Object local = to_frame(push_frame(p), o);
  EXPECT_NEAR(local.position[0], 0.1, 1e-12);  // 10 cm ahead along d
  EXPECT_NEAR(local.position[1], 0.0, 1e-12);
  EXPECT_NEAR(local.position[2], 0.0, 1e-12);
}

TEST(Geometry, FrameRoundTrip) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Scene s = test::random_scene(1, rng);
    const Frame f = push_frame(test::random_push(s, rng));
    const Object back = from_frame(f, to_frame(f, s.objects[0]));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.position[i], s.objects[0].position[i], 1e-12);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(back.rotation[i], s.objects[0].rotation[i], 1e-12);
  }
}

// The mirror image across the push line: the world-frame reflection written out in the tests, a
// proper rotation, the same size, and mirroring twice gives the object back.
TEST(Geometry, MirrorAcrossThePushLine) {
  std::mt19937_64 rng(31);
  const Scene s = test::random_scene(6, rng);
  const Push push = test::random_push(s, rng);
  const Frame f = push_frame(push);
  const Scene want = test::mirrored_scene(s, push);
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const Object m = mirrored_across_push(f, s.objects[k]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.position[i], want.objects[k].position[i], 1e-12);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(m.rotation[i], want.objects[k].rotation[i], 1e-12);
    EXPECT_EQ(m.size, s.objects[k].size);
    EXPECT_NEAR(determinant(m.rotation), 1.0, 1e-12);
    const Object back = mirrored_across_push(f, m);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.position[i], s.objects[k].position[i], 1e-12);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(back.rotation[i], s.objects[k].rotation[i], 1e-12);
  }
  // A point on the push line is its own image; one beside it lands on the other side.
  const Object on_line = {"", push.endpoint, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}};
  const Object image = mirrored_across_push(f, on_line);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(image.position[i], push.endpoint[i], 1e-12);
  Object beside = on_line;
  beside.position[0] -= 0.2 * push.direction[1];  // 0.2 m along y of the push frame
  beside.position[1] += 0.2 * push.direction[0];
  EXPECT_NEAR(to_frame(f, mirrored_across_push(f, beside)).position[1], -0.2, 1e-12);
}

TEST(Geometry, NearestRotationOfRotationIsItself) {
  const Mat3 r = test::rotation_ypr(0.4, -0.2, 1.1);
  const Mat3 n = nearest_rotation(r);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(n[i], r[i], 1e-12);
}

TEST(Geometry, NearestRotationProjectsNoiseAndReflections) {
  const Mat3 r = test::rotation_ypr(1.0, 0.3, -0.5);
  Mat3 noisy = r;
  for (int i = 0; i < 9; ++i) noisy[i] += 0.05 * std::sin(3.0 * i + 1);
  const Mat3 n = nearest_rotation(noisy);
  EXPECT_LT(orthonormality_error(n), 1e-12);
  EXPECT_NEAR(determinant(n), 1.0, 1e-12);
  EXPECT_LT(rotation_angle(n, r), 0.1);
  // A reflection's nearest proper rotation still has det +1.
  const Mat3 reflect{1, 0, 0, 0, 1, 0, 0, 0, -1};
  EXPECT_NEAR(determinant(nearest_rotation(reflect)), 1.0, 1e-12);
}

TEST(Geometry, NearestRotationRejectsNonFinite) {
  Mat3 m{1, 0, 0, 0, 1, 0, 0, 0, 1};
  m[4] = NAN;
  EXPECT_THROW(nearest_rotation(m), Error);
}

TEST(Geometry, RotationAngle) {
  const Mat3 a = test::rotation_ypr(0.2, 0, 0), b = test::rotation_ypr(0.7, 0, 0);
  EXPECT_NEAR(rotation_angle(a, b), 0.5, 1e-9);
  EXPECT_NEAR(rotation_angle(a, a), 0.0, 1e-6);
}

TEST(Geometry, InvalidPushesAreRejected) {
  EXPECT_THROW(push_frame({{0, 0, 0}, {0, 0, 0}}), Error);
  EXPECT_THROW(push_frame({{1, 0, 0.1}, {0, 0, 0}}), Error);
  EXPECT_THROW(push_frame({{NAN, 0, 0}, {0, 0, 0}}), Error);
  EXPECT_THROW(push_frame({{1, 0, 0}, {0, INFINITY, 0}}), Error);
}

}  // namespace
}  // namespace pushgn
