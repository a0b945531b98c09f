// Planning-scene files: frame, reachable region and obstacles, and line-numbered errors; plain
// scene files read exactly as before.
#include <gtest/gtest.h>

#include <fstream>

#include "planner/planner_test_support.hpp"
#include "pushgn/io.hpp"
#include "pushgn/planner.hpp"

namespace pushgn {
namespace {

const char* kObjects = R"("objects": [
    {"name": "a", "position": [0, 0, 0.05], "rotation": [1,0,0, 0,1,0, 0,0,1], "size": [0.1, 0.1, 0.1]}
  ])";

std::string doc(const std::string& extra) {
  return std::string("{\n  ") + kObjects + (extra.empty() ? "" : ",\n" + extra) + "\n}";
}

std::string error_of(const std::string& text) {
  try {
    parse_planning_scene(text, "s.json", testing::TempDir());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PlanningScene, DefaultsWithoutExtras) {
  const PlanningScene ps = parse_planning_scene(doc(""));
  ASSERT_EQ(ps.scene.objects.size(), 1u);
  EXPECT_EQ(ps.frame.right, (Vec3{1, 0, 0}));
  EXPECT_EQ(ps.frame.forward, (Vec3{0, 1, 0}));
  EXPECT_FALSE(ps.reachable.has_value());
  EXPECT_TRUE(ps.obstacles.boxes.empty());
}

TEST(PlanningScene, FrameReachableAndObstacles) {
  const std::string dir = testing::TempDir();
  const std::string mesh = test::temp_path("tri.obj");
  std::ofstream(mesh) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string text = doc(R"(  "frame": {"right": [0, 2, 0], "forward": [-1, 0, 0]},
  "reachable": {"min": [-0.5, -0.2], "max": [0.6, 0.9]},
  "obstacles": [
    {"box": {"position": [0.5, 0, 0.1], "rotation": [1,0,0, 0,1,0, 0,0,1], "size": [0.02, 1, 0.2]}},
    {"mesh": ")" + mesh.substr(dir.size() + 1) +
                               R"("}
  ])");
  const std::string path = test::temp_path("scene.json");
  std::ofstream(path) << text;
  const PlanningScene ps = load_planning_scene(path);
  EXPECT_NEAR(ps.frame.right[1], 1.0, 1e-15);  // normalised
  EXPECT_EQ(ps.frame.forward, (Vec3{-1, 0, 0}));
  ASSERT_TRUE(ps.reachable.has_value());
  EXPECT_EQ(ps.reachable->min[1], -0.2);
  EXPECT_EQ(ps.reachable->max[0], 0.6);
  ASSERT_EQ(ps.obstacles.boxes.size(), 1u);
  EXPECT_EQ(ps.obstacles.boxes[0].size[1], 1.0);
  ASSERT_EQ(ps.obstacles.meshes.size(), 1u);
  EXPECT_EQ(ps.obstacles.meshes[0].triangles.size(), 1u);
  // The plain scene reader ignores the extras and reads the same objects.
  const Scene plain = load_scene(path);
  ASSERT_EQ(plain.objects.size(), 1u);
  EXPECT_EQ(plain.objects[0].position, ps.scene.objects[0].position);
}

TEST(PlanningScene, ErrorsNameLineAndField) {
  std::string e = error_of(doc(R"(  "frame": {"right": [1, 0, 1], "forward": [0, 1, 0]})"));
  EXPECT_NE(e.find("s.json:5: frame"), std::string::npos) << e;
  EXPECT_NE(e.find("horizontal"), std::string::npos) << e;
  e = error_of(doc(R"(  "frame": {"right": [1, 0, 0]})"));
  EXPECT_NE(e.find("missing field \"forward\""), std::string::npos) << e;
  e = error_of(doc(R"(  "reachable": {"min": [1, 0], "max": [0, 1]})"));
  EXPECT_NE(e.find("s.json:5: reachable: min must be below max"), std::string::npos) << e;
  e = error_of(doc(R"(  "reachable": {"min": [1], "max": [0, 1]})"));
  EXPECT_NE(e.find("reachable.min: expected an array of 2 numbers"), std::string::npos) << e;
  e =
      error_of(doc("  \"obstacles\": [\n    {\"box\": {\"position\": [0, 0, 0], \"rotation\": [1,0,0, 0,1,0, 0,0,1], "
                   "\"size\": [0, 1, 1]}}\n  ]"));
  EXPECT_NE(e.find("s.json:6: obstacles[0].box.size"), std::string::npos) << e;
  e = error_of(doc("  \"obstacles\": [\n    {\"mesh\": \"missing.obj\"}\n  ]"));
  EXPECT_NE(e.find("s.json:6: obstacles[0].mesh"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open OBJ file"), std::string::npos) << e;
  e = error_of(doc("  \"obstacles\": [\n    {\"cylinder\": 1}\n  ]"));
  EXPECT_NE(e.find("s.json:6: obstacles[0]: expected {\"box\""), std::string::npos) << e;
  e = error_of("{\"objects\": []}");
  EXPECT_NE(e.find("non-empty array"), std::string::npos) << e;
  e = error_of("{\"objects\": [");
  EXPECT_NE(e.find("s.json:1"), std::string::npos) << e;
}

}  // namespace
}  // namespace pushgn
