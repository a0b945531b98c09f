// ObservationFilter: untouched boxes averaged (origin too), moves and predicted moves start over.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planner_test_support.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/planner.hpp"

namespace pushgn {
namespace {

using test::box;

constexpr double kNoiseM = 0.005, kNoiseDeg = 2.0;

Scene truth() {
  return Scene{{box("a", 0.40, 0.00, 0.06, 0.04, 0.05, 10), box("b", 0.50, 0.10, 0.05, 0.05, 0.05, -30)}};
}

// What a camera with the filter's noise reports.
Scene noisy(const Scene& s, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Scene out = s;
  for (Object& o : out.objects) {
    const double dx = kNoiseM * n(rng), dy = kNoiseM * n(rng);
    o = moved_on_table(o, dx, dy, kNoiseDeg * M_PI / 180.0 * n(rng));
  }
  return out;
}

double planar_error(const Object& a, const Object& b) {
  return std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1]);
}

bool same_pose(const Object& a, const Object& b) { return a.position == b.position && a.rotation == b.rotation; }

TEST(ObservationFilter, WithoutNoiseObservationsPassThrough) {
  ObservationFilter f(0.0, 0.0);
  const Scene first = truth();
  Scene second = first;
  second.objects[1] = moved_on_table(second.objects[1], 0.001, 0.0, 0.0);
  f.observe(first);
  f.observe(second);
  EXPECT_TRUE(same_pose(f.scene().objects[1], second.objects[1]));
  EXPECT_TRUE(same_pose(f.origin().objects[1], first.objects[1]));
}

TEST(ObservationFilter, AnUntouchedBoxIsAveragedAndSoIsItsOrigin) {
  // 500 replanning loops of 4 observations of a scene nothing moves, as evalplan's noisy family
  // makes them: the fused estimate's error and its apparent displacement from the origin, against
  // those of the raw last observation (whose displacement from the first is two noise draws).
  std::mt19937_64 rng(7);
  const Scene t = truth();
  double fused_err = 0, raw_err = 0, fused_moved = 0, raw_moved = 0;
  int same = 0, count = 0;
  for (int loop = 0; loop < 500; ++loop) {
    ObservationFilter f(kNoiseM, kNoiseDeg);
    const Scene first = noisy(t, rng);
    Scene last = first;
    f.observe(first);
    for (int k = 1; k < 4; ++k) f.observe(last = noisy(t, rng));
    for (std::size_t i = 0; i < t.objects.size(); ++i, ++count) {
      const Object& e = f.scene().objects[i];
      fused_err += std::pow(planar_error(e, t.objects[i]), 2);
      raw_err += std::pow(planar_error(last.objects[i], t.objects[i]), 2);
      fused_moved += std::pow(planar_error(e, f.origin().objects[i]), 2);
      raw_moved += std::pow(planar_error(last.objects[i], first.objects[i]), 2);
      same += same_pose(e, f.origin().objects[i]);
      EXPECT_NEAR(e.position[2], t.objects[i].position[2], 1e-12);
      EXPECT_LT(orthonormality_error(e.rotation), 1e-12);
    }
  }
  // The mean of 4 draws has half the noise's standard error; a false alarm of the 99 % gate
  // (about 3 % of loops) costs a box its average, so the bounds leave room for them.
  EXPECT_LT(std::sqrt(fused_err / raw_err), 0.6);
  EXPECT_GT(std::sqrt(fused_err / raw_err), 0.4);
  EXPECT_LT(std::sqrt(fused_moved / raw_moved), 0.3);
  EXPECT_GT(same, count * 9 / 10);
}

TEST(ObservationFilter, ABoxSeenFarFromItsEstimateStartsOverAndKeepsItsOrigin) {
  std::mt19937_64 rng(11);
  ObservationFilter f(kNoiseM, kNoiseDeg);
  Scene t = truth();
  for (int k = 0; k < 4; ++k) f.observe(noisy(t, rng));
  const Object origin_before = f.origin().objects[0];
  t.objects[0] = moved_on_table(t.objects[0], 0.05, 0.0, 0.3);  // pushed 5 cm, turned 17 deg
  const Scene seen = noisy(t, rng);
  f.observe(seen);
  EXPECT_TRUE(same_pose(f.scene().objects[0], seen.objects[0]));
  EXPECT_TRUE(same_pose(f.origin().objects[0], origin_before));
  EXPECT_FALSE(same_pose(f.scene().objects[1], seen.objects[1]));  // b still averaged
  EXPECT_TRUE(same_pose(f.origin().objects[1], f.scene().objects[1]));
  // The new segment averages again.
  f.observe(noisy(t, rng));
  EXPECT_LT(planar_error(f.scene().objects[0], t.objects[0]), 0.02);
  EXPECT_TRUE(same_pose(f.origin().objects[0], origin_before));
}

TEST(ObservationFilter, ABoxPredictedToMoveStartsOverEvenWhenItIsSeenWhereItWas) {
  std::mt19937_64 rng(13);
  ObservationFilter f(kNoiseM, kNoiseDeg);
  const Scene t = truth();
  for (int k = 0; k < 4; ++k) f.observe(noisy(t, rng));
  Scene predicted = f.scene();
  predicted.objects[0] = moved_on_table(predicted.objects[0], 0.01, 0.0, 0.0);  // 1 cm: within the gate
  const Object origin_before = f.origin().objects[0];
  f.expect(predicted);
  const Scene seen = noisy(t, rng);
  f.observe(seen);
  EXPECT_TRUE(same_pose(f.scene().objects[0], seen.objects[0]));
  EXPECT_TRUE(same_pose(f.origin().objects[0], origin_before));
  EXPECT_FALSE(same_pose(f.scene().objects[1], seen.objects[1]));
}

TEST(ObservationFilter, ATippedBoxIsNeverAveragedWithItsUprightPose) {
  ObservationFilter f(kNoiseM, kNoiseDeg);
  const Scene t = truth();
  f.observe(t);
  Scene tipped = t;
  Object& o = tipped.objects[0];
  o.rotation = {1, 0, 0, 0, 0, -1, 0, 1, 0};  // on another face, same centre
  f.observe(tipped);
  EXPECT_TRUE(same_pose(f.scene().objects[0], o));
}

TEST(ObservationFilter, BadInputIsAnErrorNamingIt) {
  EXPECT_THROW(ObservationFilter(-0.001, 2.0), Error);
  EXPECT_THROW(ObservationFilter(0.005, std::nan("")), Error);
  ObservationFilter f(kNoiseM, kNoiseDeg);
  EXPECT_THROW(f.expect(truth()), Error);
  EXPECT_THROW(f.observe(Scene{}), Error);
  Scene bad = truth();
  bad.objects[0].position[0] = std::nan("");
  EXPECT_THROW(f.observe(bad), Error);
  f.observe(truth());
  Scene fewer = truth();
  fewer.objects.pop_back();
  try {
    f.observe(fewer);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the first had 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(f.expect(fewer), Error);
}

}  // namespace
}  // namespace pushgn
