// Canonical box frames: the 24 descriptions of one box give one model input and one prediction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "pushgn/pushgn.hpp"
#include "unit/test_support.hpp"

namespace pushgn {
namespace {

// All 24 proper signed permutations, built independently of the code under test: every
// permutation of the axes with every sign pattern, kept when the determinant is +1.
std::vector<AxisMap> all_axis_maps() {
  std::vector<AxisMap> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 m{};
      AxisMap a;
      for (int j = 0; j < 3; ++j) {
        const int s = (signs >> j) & 1 ? -1 : 1;
        m[p[j] * 3 + j] = s;  // column j = s * e_{p[j]}
        a.a[j] = static_cast<std::int8_t>(s * (p[j] + 1));
      }
      if (determinant(m) > 0) out.push_back(a);
    }
  }
  return out;
}

// The box `o` described another way: rotation R P, sizes permuted with it (relabel_axes is
// checked against this matrix product below).
Object described(const Object& o, const AxisMap& map) {
  Mat3 p{};
  for (int j = 0; j < 3; ++j) p[(std::abs(map.a[j]) - 1) * 3 + j] = map.a[j] > 0 ? 1 : -1;
  Object d = o;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      double v = 0;
      for (int k = 0; k < 3; ++k) v += o.rotation[r * 3 + k] * p[k * 3 + c];
      d.rotation[r * 3 + c] = v;
    }
  }
  for (int j = 0; j < 3; ++j) d.size[j] = o.size[std::abs(map.a[j]) - 1];
  return d;
}

TEST(BoxAxes, TwentyFourProperRelabellings) { EXPECT_EQ(all_axis_maps().size(), 24u); }

TEST(BoxAxes, RelabelIsTheMatrixProductAndUnrelabelItsInverse) {
  std::mt19937_64 rng(3);
  const Scene s = test::random_scene(4, rng);
  for (const Object& o : s.objects) {
    for (const AxisMap& m : all_axis_maps()) {
      const Object r = relabel_axes(o, m), d = described(o, m);
      EXPECT_EQ(r.rotation, d.rotation);
      EXPECT_EQ(r.size, d.size);
      EXPECT_EQ(r.position, o.position);
      EXPECT_EQ(unrelabel_rotation(r.rotation, m), o.rotation);
    }
  }
}

TEST(BoxAxes, EveryDescriptionHasTheSameCanonicalForm) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Scene s = test::random_scene(3, rng);
    for (const Object& o : s.objects) {
      const Object want = relabel_axes(o, canonical_axes(o));
      for (const AxisMap& m : all_axis_maps()) {
        const Object d = described(o, m);
        const Object got = relabel_axes(d, canonical_axes(d));
        ASSERT_EQ(got.rotation, want.rotation);
        ASSERT_EQ(got.size, want.size);
      }
    }
  }
}

TEST(BoxAxes, CanonicalFormFollowsTheRules) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Object o = test::random_scene(1, rng).objects[0];
    const Object c = relabel_axes(o, canonical_axes(o));
    const Mat3& r = c.rotation;
    EXPECT_GT(r[8], 0) << "z points up";
    EXPECT_GE(std::abs(r[8]), std::abs(r[6]));
    EXPECT_GE(std::abs(r[8]), std::abs(r[7])) << "z is the axis closest to vertical";
    EXPECT_GE(c.size[0], c.size[1]) << "x is the longer footprint edge";
    EXPECT_GE(r[0], 0) << "x points towards +x of the push frame";
    EXPECT_NEAR(determinant(r), 1.0, 1e-12);
  }
}

TEST(BoxAxes, TiesAreDeterministicAndFollowTheDocumentedRule) {
  const double h = std::sqrt(0.5);
  // A square footprint exactly at 45 degrees to the push: the lower axis index wins.
  Object square;
  square.rotation = {h, -h, 0, h, h, 0, 0, 0, 1};
  square.size = {0.1, 0.1, 0.05};
  EXPECT_EQ(canonical_axes(square), (AxisMap{{1, 2, 3}}));
  // Tilted exactly 45 degrees about x: axes 1 and 2 are equally vertical; the lower one is up.
  Object tilted;
  tilted.rotation = {1, 0, 0, 0, h, -h, 0, h, h};
  tilted.size = {0.05, 0.1, 0.2};
  const AxisMap t = canonical_axes(tilted);
  EXPECT_EQ(t.a[2], 2);
  EXPECT_EQ(t, canonical_axes(tilted));
  // A long edge exactly across the push: x points towards +y of the push frame.
  Object across;
  across.rotation = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // given x along +y
  across.size = {0.2, 0.1, 0.05};
  const Object c = relabel_axes(across, canonical_axes(across));
  EXPECT_EQ(c.rotation[3], 1.0) << "canonical x = +y";
  EXPECT_EQ(c.size, (Vec3{0.2, 0.1, 0.05}));
}

// Two predictions of one scene, its boxes described by maps_a and maps_b: the same positions and
// the same physical orientations.
void expect_same_scene(const Scene& a, const Scene& b, const std::vector<AxisMap>& maps_a,
                       const std::vector<AxisMap>& maps_b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.objects[i].position[k], b.objects[i].position[k], 1e-6) << "object " << i;
    // a = Q P_a and b = Q P_b for one physical orientation Q.
    const Mat3 qa = unrelabel_rotation(a.objects[i].rotation, maps_a[i]);
    const Mat3 qb = unrelabel_rotation(b.objects[i].rotation, maps_b[i]);
    EXPECT_LT(rotation_angle(qa, qb), 1e-6) << "object " << i;
  }
}

// Predictions for a scene whose boxes are described by `maps` (one per box).
std::vector<Scene> predict_described(Predictor& p, const Scene& s, const std::vector<AxisMap>& maps,
                                     std::span<const Push> pushes) {
  Scene d = s;
  for (std::size_t i = 0; i < s.objects.size(); ++i) d.objects[i] = described(s.objects[i], maps[i]);
  std::vector<Scene> out;
  p.predict(d, pushes, out);
  return out;
}

TEST(BoxAxes, CanonicalModelPredictsOneSceneForEveryDescription) {
  Architecture arch = test::small_architecture(16, 3);
  arch.box_frames = BoxFrames::canonical;
  Predictor p(Model(ModelParams::random(arch, 5)));
  const std::vector<AxisMap> all = all_axis_maps();
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<int> pick(0, 23);
  for (int trial = 0; trial < 10; ++trial) {
    const Scene s = test::random_scene(4, rng);
    const std::vector<Push> pushes = {test::random_push(s, rng), test::random_push(s, rng)};
    const std::vector<AxisMap> identity(4);
    const std::vector<Scene> want = predict_described(p, s, identity, pushes);
    for (int d = 0; d < 24; ++d) {
      // Every box described the d-th way, and every box a random way.
      std::vector<AxisMap> same(4, all[d]), mixed(4);
      for (AxisMap& m : mixed) m = all[pick(rng)];
      for (const auto& maps : {same, mixed}) {
        const std::vector<Scene> got = predict_described(p, s, maps, pushes);
        for (std::size_t k = 0; k < pushes.size(); ++k) expect_same_scene(got[k], want[k], maps, identity);
      }
    }
  }
}

TEST(BoxAxes, GivenFramesModelSeesDescriptionsAsDifferentInputs) {
  // The reason for canonical frames: the same test fails for a model that takes boxes as given.
  Predictor p(Model(ModelParams::random(test::small_architecture(16, 3), 5)));
  std::mt19937_64 rng(13);
  const Scene s = test::random_scene(3, rng);
  const std::vector<Push> pushes = {test::random_push(s, rng)};
  const std::vector<AxisMap> identity(3), turned(3, AxisMap{{2, -1, 3}});
  const Scene a = predict_described(p, s, identity, pushes)[0];
  const Scene b = predict_described(p, s, turned, pushes)[0];
  double worst = 0;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a.objects[i].position[k] - b.objects[i].position[k]));
  }
  EXPECT_GT(worst, 1e-5);
}

TEST(BoxAxes, CanonicalFlagSurvivesTheWeightFile) {
  Architecture arch = test::small_architecture(8, 2);
  arch.box_frames = BoxFrames::canonical;
  const std::vector<std::byte> bytes = serialize_weights(ModelParams::random(arch, 1));
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 4, 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(parse_weights(bytes).arch.box_frames, BoxFrames::canonical);
  // A model of boxes as given stays a version 1 file that earlier readers understand.
  const std::vector<std::byte> given = serialize_weights(ModelParams::random(test::small_architecture(8, 2), 1));
  std::memcpy(&version, given.data() + 4, 4);
  EXPECT_EQ(version, 1u);
  EXPECT_EQ(parse_weights(given).arch.box_frames, BoxFrames::given);
}

}  // namespace
}  // namespace pushgn
