// Shape and material node inputs (docs/model.md, "Shape inputs", "Material inputs"): one input per
// physical cylinder whatever its description, the decode back to the caller's description, the
// material columns and their priors, the weight format, scene JSON and the reference against the
// fast path.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "pushgn/geometry.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/io.hpp"
#include "pushgn/model.hpp"
#include "pushgn/node_inputs.hpp"
#include "pushgn/shape.hpp"

namespace pushgn {
namespace {

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

Mat3 rz(double t) { return {std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1}; }

// A proper rotation from three random angles.
Mat3 random_rotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const double b = angle(rng);
  const Mat3 rx{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
  return multiply(rz(angle(rng)), multiply(rx, rz(angle(rng))));
}

Object cylinder(const Vec3& position, const Mat3& rotation, double r = 0.04, double h = 0.15) {
  Object c;
  c.shape = ShapeKind::cylinder;
  c.position = position;
  c.rotation = rotation;
  c.size = {2 * r, 2 * r, h};
  return c;
}

Architecture shape_material_arch() {
  Architecture a = Architecture::paper();
  a.box_frames = BoxFrames::canonical;
  a.set_pusher_inputs(true);
  a.set_shape_inputs(true);
  a.set_material_inputs(true);
  return a;
}

TEST(ShapeInputs, SchemaIsObjectPusherShapeMaterial) {
  const NodeInputSchema s = node_input_schema(shape_material_arch());
  ASSERT_EQ(s.count, 4);
  EXPECT_EQ(s.groups[2], NodeInputGroup::shape);
  EXPECT_EQ(s.groups[3], NodeInputGroup::material);
  EXPECT_EQ(s.width(), 15 + 2 + 2 + 4);
  EXPECT_EQ(shape_material_arch().node_in, 23);
  EXPECT_STREQ(node_input_group_info(NodeInputGroup::material).name, "material");
}

TEST(ShapeInputs, EveryDescriptionOfOneCylinderIsOneInputBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> spin(-M_PI, M_PI);
  const Mat3 flip{1, 0, 0, 0, -1, 0, 0, 0, -1};  // the axis end for end
  const Push push{{0.6, 0.8, 0}, {0.3, 0.1, 0.065}};
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 r = random_rotation(rng);
    Scene a, b;
    a.objects = {cylinder({0.4, 0.2, 0.05}, r)};
    Mat3 other = multiply(r, rz(spin(rng)));
    if (trial % 2) other = multiply(other, flip);
    b.objects = {cylinder({0.4, 0.2, 0.05}, other)};
    for (BoxFrames frames : {BoxFrames::given, BoxFrames::canonical}) {
      const GraphBatch ga = build_push_graphs(a, {&push, 1}, frames);
      const GraphBatch gb = build_push_graphs(b, {&push, 1}, frames);
      ASSERT_EQ(ga.nodes, gb.nodes) << "trial " << trial;
      EXPECT_EQ(ga.shapes, (std::vector<float>{0, 1}));
      EXPECT_EQ(ga.node_axes[0], AxisMap{});
    }
  }
}

TEST(ShapeInputs, EveryGraphOfABatchKeepsItsNodesShapes) {
  Scene scene;
  scene.objects = {{"box", {0.3, -0.2, 0.05}, rz(0.4), {0.1, 0.15, 0.1}},
                   cylinder({0.4, 0.0, 0.075}, rz(1.0)),
                   cylinder({0.55, 0.1, 0.04}, Mat3{0, 0, 1, 0, 1, 0, -1, 0, 0}, 0.04, 0.2)};
  const std::vector<Push> pushes = {
      {{1, 0, 0}, {0.4, 0, 0.065}}, {{0, 1, 0}, {0.55, 0.1, 0.065}}, {{1, 0, 0}, {0.3, -0.2, 0.065}}};
  const GraphBatch b = build_push_graphs(scene, pushes, BoxFrames::canonical);
  std::vector<float> want;
  for (std::size_t p = 0; p < pushes.size(); ++p) want.insert(want.end(), {1, 0, 0, 1, 0, 1});
  EXPECT_EQ(b.shapes, want);
  // A hand-built batch without shape rows (all boxes) that gets a graph appended keeps its boxes.
  GraphBatch hand = build_push_graphs({{scene.objects[0]}}, {&pushes[0], 1});
  hand.shapes.clear();
  append_push_graph(hand, scene, pushes[1]);
  EXPECT_EQ(hand.shapes, (std::vector<float>{1, 0, 1, 0, 0, 1, 0, 1}));
}

TEST(ShapeInputs, APredictionKeepsTheCallersSpinAndShape) {
  Predictor p(Model(ModelParams::random(shape_material_arch(), 3)));
  std::mt19937_64 rng(11);
  const Push push{{1, 0, 0}, {0.35, 0.0, 0.065}};
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 r = random_rotation(rng);
    const double phi = 0.1 * trial - 1;
    Scene a, b;
    Object box{"crate", {0.6, 0.2, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.12, 0.1}};
    a.objects = {cylinder({0.4, 0.0, 0.05}, r), box};
    b.objects = {cylinder({0.4, 0.0, 0.05}, multiply(r, rz(phi))), box};
    a.objects[0].friction = b.objects[0].friction = 0.5;
    std::vector<Scene> pa, pb;
    p.predict(a, {&push, 1}, pa);
    p.predict(b, {&push, 1}, pb);
    const Object& ca = pa[0].objects[0];
    const Object& cb = pb[0].objects[0];
    EXPECT_EQ(ca.shape, ShapeKind::cylinder);
    EXPECT_EQ(ca.size, a.objects[0].size);
    EXPECT_EQ(ca.friction, 0.5);
    EXPECT_LT(orthonormality_error(ca.rotation), 1e-9);
    EXPECT_NEAR(determinant(ca.rotation), 1.0, 1e-9);
    EXPECT_EQ(ca.position, cb.position);  // one input, one output
    // The same axis, and b's spin kept: R_b' = R_a' Rz(phi).
    const Mat3 want = multiply(ca.rotation, rz(phi));
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(cb.rotation[k], want[k], 1e-6) << "trial " << trial << " entry " << k;
    EXPECT_LT(orientation_change(ca, cb), 1e-6);
  }
}

TEST(ShapeInputs, AxisReadBackIsThePrincipalEigenvectorSignedNearTheInput) {
  float f[kNodeFeatures] = {};
  const Vec3 a{0.6, 0.0, -0.8};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f[3 + 3 * i + j] = static_cast<float>(a[i] * a[j]);
  f[3 + 1] += 0.01f;  // an asymmetric error is symmetrised away
  const Vec3 got = cylinder_axis_from_features(f, {-0.6, 0.0, 0.8});
  EXPECT_NEAR(got[0], -0.6, 1e-2);
  EXPECT_NEAR(got[2], 0.8, 1e-2);
  EXPECT_NEAR(std::hypot(got[0], got[1], got[2]), 1.0, 1e-12);
}

TEST(MaterialInputs, ColumnsAreLogsAndFlagsOrThePrior) {
  Object box{"b", {0, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.2, 0.1}};
  float m[kMaterialFeatures];
  material_features(box, m);
  EXPECT_NEAR(m[0], std::log(std::sqrt(0.2)), 1e-6);  // the geometric mean of 0.2 and 1
  EXPECT_EQ(m[1], 0.0f);
  EXPECT_NEAR(m[2], std::log(0.002 * std::sqrt(100.0 * 3000.0)), 1e-5);
  EXPECT_EQ(m[3], 0.0f);
  box.friction = 0.8;
  box.mass = 2.5;
  material_features(box, m);
  EXPECT_NEAR(m[0], std::log(0.8), 1e-7);
  EXPECT_EQ(m[1], 1.0f);
  EXPECT_NEAR(m[2], std::log(2.5), 1e-7);
  EXPECT_EQ(m[3], 1.0f);
}

TEST(MaterialInputs, AModelWithThemReadsThemAndOneWithoutIgnoresThem) {
  Scene light, heavy;
  light.objects = {{"a", {0.4, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}},
                   {"b", {0.55, 0.02, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}}};
  heavy = light;
  light.objects[0].mass = 0.1;
  heavy.objects[0].mass = 20;
  const Push push{{1, 0, 0}, {0.4, 0, 0.065}};
  Architecture blind = Architecture::paper();
  blind.set_shape_inputs(true);
  for (bool told : {false, true}) {
    Predictor p(Model(ModelParams::random(told ? shape_material_arch() : blind, 5)));
    std::vector<Scene> a, b;
    p.predict(light, {&push, 1}, a);
    p.predict(heavy, {&push, 1}, b);
    if (told) {
      EXPECT_NE(a[0].objects[0].position, b[0].objects[0].position);
    } else {
      EXPECT_EQ(a[0].objects[0].position, b[0].objects[0].position);
    }
  }
}

TEST(ShapeMaterialInputs, TheFastPathMatchesTheReference) {
  const ModelParams params = ModelParams::random(shape_material_arch(), 9);
  PredictorOptions reference;
  reference.reference = true;
  Predictor fast{Model(params)}, slow{Model(params), reference};
  std::mt19937_64 rng(2);
  Scene scene;
  scene.objects = {cylinder({0.4, 0.0, 0.04}, multiply(rz(0.3), Mat3{0, 0, 1, 0, 1, 0, -1, 0, 0}), 0.04, 0.2),
                   cylinder({0.55, 0.1, 0.075}, random_rotation(rng), 0.03, 0.15),
                   {"box", {0.3, -0.2, 0.05}, rz(0.4), {0.1, 0.15, 0.1}}};
  scene.objects[1].rotation = rz(1.0);
  scene.objects[0].friction = 0.3;
  scene.objects[2].mass = 1.5;
  const std::vector<Push> pushes = {{{1, 0, 0}, {0.4, 0, 0.065}}, {{0, 1, 0}, {0.55, 0.1, 0.065}}};
  std::vector<Scene> a, b;
  fast.predict(scene, pushes, a);
  slow.predict(scene, pushes, b);
  for (std::size_t p = 0; p < pushes.size(); ++p) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[p].objects[i].position[k], b[p].objects[i].position[k], 1e-4);
      EXPECT_LT(orientation_change(a[p].objects[i], b[p].objects[i]), 1e-3);
    }
  }
}

TEST(ShapeMaterialInputs, WeightsRoundTripAsVersion6AndOthersKeepTheirVersion) {
  const std::string path = (std::filesystem::temp_directory_path() / "pushgn_v6_test.pgnw").string();
  const ModelParams params = ModelParams::random(shape_material_arch(), 4);
  write_weights(path, params);
  const Model m = Model::load(path);
  EXPECT_TRUE(m.architecture().shape_inputs);
  EXPECT_TRUE(m.architecture().material_inputs);
  EXPECT_EQ(m.architecture().node_in, 23);
  EXPECT_EQ(encode_architecture(params.arch).format_version, 6u);
  Architecture plain = Architecture::paper();
  plain.set_pusher_inputs(true);
  EXPECT_EQ(encode_architecture(plain).format_version, 3u);
  std::filesystem::remove(path);
}

TEST(ShapeJson, CylindersAndMaterialRoundTrip) {
  const std::string text = R"({"objects": [
    {"name": "can", "shape": "cylinder", "radius": 0.033, "height": 0.12, "position": [0.4, 0, 0.06],
     "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1], "friction": 0.35, "mass": 0.38},
    {"name": "crate", "position": [0.6, 0, 0.05], "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1], "size": [0.1, 0.1, 0.1],
     "density": 500}]})";
  const Scene s = parse_scene(text, "scene.json");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].shape, ShapeKind::cylinder);
  EXPECT_EQ(s.objects[0].size, (Vec3{0.066, 0.066, 0.12}));
  EXPECT_EQ(s.objects[0].friction, 0.35);
  EXPECT_EQ(s.objects[0].mass, 0.38);
  EXPECT_FALSE(s.objects[1].friction);
  EXPECT_NEAR(*s.objects[1].mass, 0.5, 1e-12);  // 500 kg/m^3 x 1 litre
  const Scene back = parse_scene(scene_to_json(s), "again");
  EXPECT_EQ(back.objects[0].size, s.objects[0].size);
  EXPECT_EQ(back.objects[0].shape, ShapeKind::cylinder);
  EXPECT_EQ(back.objects[1].mass, s.objects[1].mass);
}

TEST(ShapeJson, BadShapesAndMaterialAreNamedErrors) {
  const auto error_of = [](const std::string& object) {
    try {
      (void)parse_scene(R"({"objects": [)" + object + "]}", "s.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string pose = R"("position": [0.4, 0, 0.06], "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1])";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"shape": "sphere", )" + pose + R"(, "size": [1, 1, 1]})",
       "expected \"box\" or \"cylinder\", got \"sphere\""},
      {R"({"shape": "cylinder", )" + pose + R"(, "radius": -0.03, "height": 0.1})", "radius: must be in (0, 100] m"},
      {R"({"shape": "cylinder", )" + pose + R"(, "radius": 0, "height": 0.1})", "radius: must be in (0, 100] m"},
      {R"({"shape": "cylinder", )" + pose + R"(, "radius": 0.03})", "missing field \"height\""},
      {R"({"shape": "cylinder", )" + pose + R"(, "radius": 0.03, "height": 0.1, "size": [1, 1, 1]})",
       "a cylinder has radius and height, not size"},
      {R"({)" + pose + R"(, "size": [0.1, 0.1, 0.1], "radius": 0.05})", "a box has no radius"},
      {R"({)" + pose + R"(, "size": [0.1, 0.1, 0.1], "friction": 0})", "friction: must be in (0, 5]"},
      {R"({)" + pose + R"(, "size": [0.1, 0.1, 0.1], "friction": "high"})", "friction: expected a number"},
      {R"({)" + pose + R"(, "size": [0.1, 0.1, 0.1], "mass": 1, "density": 500})", "give mass or density, not both"},
      {R"({)" + pose + R"(, "size": [0.1, 0.1, 0.1], "mass": 1e9})", "mass: must be in (0, 10000] kg"},
  };
  for (const auto& [object, want] : cases) {
    const std::string got = error_of(object);
    EXPECT_NE(got.find(want), std::string::npos) << object << "\n  gave: " << got;
  }
  Object bad{"x", {0, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}};
  bad.friction = std::nan("");
  EXPECT_THROW(validate_object(bad, "x"), Error);
}

TEST(ShapeJson, PushRecordsKeepShapeAndMaterialAfterThePush) {
  const std::string obj =
      R"({"shape": "cylinder", "radius": 0.03, "height": 0.1, "position": [0.4, 0, 0.05], "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1]})";
  const PushRecord r = parse_push_record(
      R"({"objects_before": [)" + obj.substr(0, obj.size() - 1) +
          R"(, "friction": 0.4}], "push": {"direction": [1, 0, 0], "endpoint": [0.4, 0, 0.065]}, "objects_after": [)" +
          obj + "]}",
      "p.jsonl", 1);
  EXPECT_EQ(r.after.objects[0].shape, ShapeKind::cylinder);
  EXPECT_EQ(r.after.objects[0].friction, 0.4);
  EXPECT_THROW(
      (void)parse_push_record(
          R"({"objects_before": [)" + obj +
              R"(], "push": {"direction": [1, 0, 0], "endpoint": [0.4, 0, 0.065]}, "objects_after": [{"position": [0.4, 0, 0.05], "rotation": [1, 0, 0, 0, 1, 0, 0, 0, 1], "size": [0.1, 0.1, 0.1]}]})",
          "p.jsonl", 1),
      Error);
}

}  // namespace
}  // namespace pushgn
