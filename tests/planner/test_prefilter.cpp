// The geometric pre-filters on constructed cases: box-triangle overlap, the Embree collision
// world, and each verdict of the filter chain (start pose, first contact, reach, obstacles).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <clocale>
#include <filesystem>
#include <fstream>

#include "planner/planner_test_support.hpp"
#include "planner/prefilter.hpp"
#include "pushgn/io.hpp"

namespace pushgn {
namespace {

using detail::box_of;
using detail::CollisionWorld;
using detail::OrientedBox;
using detail::Verdict;
using test::box;

// The first object one ray meets.
detail::RayHit first_hit(const CollisionWorld& world, const Vec3& origin, const Vec3& dir, double t_max) {
  const Vec3 origins[1] = {origin};
  return world.first_object_hit(origins, dir, t_max);
}

OrientedBox unit_box() { return {{0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.5, 0.5, 0.5}}; }

TEST(BoxTriangle, SeparatingAxisCases) {
  const OrientedBox b = unit_box();
  // A vertex inside.
  EXPECT_TRUE(detail::box_overlaps_triangle(b, {0, 0, 0}, {2, 0, 0}, {0, 2, 0}));
  // Far away.
  EXPECT_FALSE(detail::box_overlaps_triangle(b, {2, 2, 2}, {3, 2, 2}, {2, 3, 2}));
  // A big triangle slicing through the box with every vertex outside.
  EXPECT_TRUE(detail::box_overlaps_triangle(b, {-5, -5, 0.1}, {5, -5, 0.1}, {0, 5, 0.1}));
  // Its plane misses the box.
  EXPECT_FALSE(detail::box_overlaps_triangle(b, {-5, -5, 0.6}, {5, -5, 0.6}, {0, 5, 0.6}));
  // In the box's mid-plane, an edge passing just beyond the corner (x + y = 1.05 > 1): only the
  // cross product of z and that edge separates them.
  EXPECT_FALSE(detail::box_overlaps_triangle(b, {0.6, 0.45, 0}, {0.45, 0.6, 0}, {3, 3, 0}));
  EXPECT_TRUE(detail::box_overlaps_triangle(b, {0.5, 0.4, 0}, {0.4, 0.5, 0}, {3, 3, 0}));
  // Touching a face is not an overlap.
  EXPECT_FALSE(detail::box_overlaps_triangle(b, {0.5, -1, -1}, {0.5, 1, -1}, {0.5, 0, 1}));
  // Rotated box: a 45 deg diamond reaches x = 0.5 * sqrt(2).
  OrientedBox r = b;
  const double c = std::sqrt(0.5);
  r.axes = {c, -c, 0, c, c, 0, 0, 0, 1};
  EXPECT_TRUE(detail::box_overlaps_triangle(r, {0.69, -1, 0}, {0.69, 1, 0}, {0.69, 0, 1}));
  EXPECT_FALSE(detail::box_overlaps_triangle(r, {0.72, -1, 0}, {0.72, 1, 0}, {0.72, 0, 1}));
}

TEST(CollisionWorld, BoxesAndRaysAgainstObjects) {
  CollisionWorld world(Obstacles{});
  const Scene s = {{box("a", 0, 0, 0.1, 0.1, 0.1), box("b", 0.3, 0, 0.1, 0.2, 0.05, 30)}};
  world.set_objects(s);
  EXPECT_EQ(world.box_hits_object(box_of(box("q", 0.08, 0, 0.1, 0.1, 0.1))), 0);
  EXPECT_EQ(world.box_hits_object(box_of(box("q", 0.1, 0, 0.1, 0.1, 0.1))), -1);    // touching
  EXPECT_EQ(world.box_hits_object(box_of(box("q", 0, 0.3, 0.1, 0.1, 0.1))), -1);    // apart
  EXPECT_EQ(world.box_hits_object(box_of(box("q", 0.3, 0, 0.02, 0.02, 0.02))), 1);  // inside b, no surface crossed
  EXPECT_EQ(world.box_hits_object(box_of(box("q", 0.3, 0, 0.5, 0.5, 0.5))), 1);     // b inside it
  EXPECT_FALSE(world.box_hits_obstacle(box_of(box("q", 0, 0, 1, 1, 1))));
  detail::RayHit h = first_hit(world, {-0.5, 0, 0.05}, {1, 0, 0}, 1.0);
  EXPECT_EQ(h.object, 0);
  EXPECT_NEAR(h.t, 0.45, 1e-6);
  h = first_hit(world, {-0.5, 0, 0.05}, {1, 0, 0}, 0.4);  // stops short
  EXPECT_EQ(h.object, -1);
  h = first_hit(world, {0.6, 0, 0.02}, {-1, 0, 0}, 1.0);
  EXPECT_EQ(h.object, 1);
  h = first_hit(world, {0.6, 0, 0.07}, {-1, 0, 0}, 1.0);  // above b (5 cm tall)
  EXPECT_EQ(h.object, 0);
  // A packet reports the nearest hit of its rays.
  const Vec3 packet[3] = {{0.6, 0.5, 0.02}, {0.6, 0, 0.07}, {0.6, 0, 0.02}};
  h = world.first_object_hit(packet, {-1, 0, 0}, 1.0);
  EXPECT_EQ(h.object, 1);
  EXPECT_NEAR(h.t, 0.3 - 0.05 / std::cos(M_PI / 6), 1e-6);  // b's face crosses y = 0 there
  // Moving the objects re-commits the scene.
  const Scene moved = {{box("a", 0, 0.5, 0.1, 0.1, 0.1), box("b", 0.3, 0, 0.1, 0.2, 0.05, 30)}};
  world.set_objects(moved);
  EXPECT_EQ(world.box_hits_object(box_of(box("q", 0.08, 0, 0.1, 0.1, 0.1))), -1);
  EXPECT_EQ(first_hit(world, {-0.5, 0, 0.07}, {1, 0, 0}, 2.0).object, -1);
  // A different object count rebuilds it.
  world.set_objects({{box("a", 0, 0, 0.1, 0.1, 0.1)}});
  EXPECT_EQ(first_hit(world, {0.6, 0, 0.02}, {-1, 0, 0}, 1.0).object, 0);
}

// The push along +x ending at the centre of a 10 cm cube at the origin starts at x = -0.165.
struct Case {
  Scene scene = {{box("a", 0, 0, 0.1, 0.1, 0.1)}};
  Obstacles obstacles;
  PlannerSetup setup;
  Push push{{1, 0, 0}, {0, 0, 0.065}};

  Verdict run() {
    setup.obstacles = obstacles;
    CollisionWorld world(obstacles);
    world.set_objects(scene);
    const detail::PushPath path = detail::push_path(scene, 0, push, setup.pusher);
    return detail::prefilter(world, 0, push, path, setup);
  }
};

TEST(Prefilter, StartPoseIsTenCentimetresBeforeTheFootprint) {
  Case c;
  const detail::PushPath path = detail::push_path(c.scene, 0, c.push, c.setup.pusher);
  EXPECT_NEAR(path.start[0], -0.05 - 0.10 - 0.015, 1e-12);
  EXPECT_NEAR(path.start[1], 0, 1e-12);
  EXPECT_NEAR(path.start[2], 0.065, 1e-12);
  EXPECT_NEAR(path.length, 0.165, 1e-12);
  // A diagonal push on a turned box: the nearest footprint corner sets the start.
  const Object turned = box("t", 0, 0, 0.1, 0.1, 0.1, 45);
  const Vec3 s = push_start(turned, {{1, 0, 0}, {0.01, 0, 0.065}}, Pusher{});
  EXPECT_NEAR(s[0], -0.05 * std::sqrt(2.0) - 0.115, 1e-12);
  EXPECT_EQ(c.run(), Verdict::pass);
}

TEST(Prefilter, OutsideTheReachableRegion) {
  Case c;
  c.setup.reachable = {{-0.1, -1}, {1, 1}};  // the start at x = -0.165 is outside
  EXPECT_EQ(c.run(), Verdict::outside_reach);
  c.setup.reachable = {{-1, -1}, {-0.01, 1}};  // the endpoint at x = 0 is outside
  EXPECT_EQ(c.run(), Verdict::outside_reach);
}

TEST(Prefilter, StartPoseCollisions) {
  Case c;
  c.scene.objects.push_back(box("c", -0.17, 0, 0.05, 0.05, 0.05));
  EXPECT_EQ(c.run(), Verdict::start_collision);
  Case o;
  o.obstacles.boxes.push_back(box("wall", -0.165, 0.05, 0.05, 0.05, 0.3));  // clips the pusher's side
  EXPECT_EQ(o.run(), Verdict::start_collision);
  Case inside;
  inside.obstacles.boxes.push_back(box("crate", -0.165, 0, 0.2, 0.3, 0.4));  // swallows the pusher whole
  inside.obstacles.boxes.back().position[2] = 0.065;
  EXPECT_EQ(inside.run(), Verdict::start_collision);
}

TEST(Prefilter, FirstContactMustBeTheTarget) {
  Case c;
  c.scene.objects.push_back(box("c", -0.09, 0.03, 0.04, 0.04, 0.04));  // in the way, off the centre line
  EXPECT_EQ(c.run(), Verdict::other_object_first);
  Case behind;
  behind.scene.objects.push_back(box("c", 0.2, 0, 0.1, 0.1, 0.1));  // beyond the endpoint: fine
  EXPECT_EQ(behind.run(), Verdict::pass);
  Case flat;
  flat.scene.objects[0] = box("a", 0, 0, 0.1, 0.1, 0.004);  // lower than the pusher's 5 mm clearance
  EXPECT_EQ(flat.run(), Verdict::no_contact);
}

TEST(Prefilter, StaticObstaclesInThePath) {
  Case c;
  c.obstacles.boxes.push_back(box("post", -0.09, 0.035, 0.02, 0.02, 0.2));
  EXPECT_EQ(c.run(), Verdict::obstacle_in_path);
  // The same post as an OBJ mesh (quads, negative indices).
  const std::string path = test::temp_path("post.obj");
  {
    std::ofstream obj(path);
    obj << "# post\no post\n";
    for (int k = 0; k < 8; ++k) {
      obj << "v " << (k & 1 ? -0.08 : -0.10) << " " << (k & 2 ? 0.045 : 0.025) << " " << (k & 4 ? 0.2 : 0.0) << "\n";
    }
    obj << "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf -4 -3 -1 -2\n";
  }
  Case m;
  m.obstacles.meshes.push_back(load_obj(path));
  EXPECT_EQ(m.obstacles.meshes[0].triangles.size(), 12u);
  EXPECT_EQ(m.run(), Verdict::obstacle_in_path);
  // A thin rod between two of the front face's ray columns (1.95 cm apart) and one beyond the
  // outermost column but inside the pusher's side: the swept box meets both.
  Case rod;
  rod.obstacles.boxes.push_back(box("rod", -0.09, 0.0098, 0.004, 0.004, 0.2));
  EXPECT_EQ(rod.run(), Verdict::obstacle_in_path);
  Case edge;
  edge.obstacles.boxes.push_back(box("rod", -0.09, 0.0405, 0.004, 0.002, 0.2));
  EXPECT_EQ(edge.run(), Verdict::obstacle_in_path);
  // Moved out of the pusher's width (0.04 either side), it no longer matters.
  Case clear;
  clear.obstacles.boxes.push_back(box("post", -0.09, 0.06, 0.02, 0.02, 0.2));
  EXPECT_EQ(clear.run(), Verdict::pass);
}

TEST(ObjFiles, BadRecordsNameTheirLine) {
  const auto error_of = [](const std::string& text) {
    const std::string path = test::temp_path("bad.obj");
    std::ofstream(path) << text;
    try {
      load_obj(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").find("bad.obj:4: face index 4 out of range"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0\n").find("bad.obj:1: a vertex needs 3"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 nan\n").find("bad.obj:1: bad vertex coordinate"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n").find("at least 3"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n").find("bad face index 'x'"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\n").find("no faces"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").find("out of range"), std::string::npos);
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1/1/1 2//1 3/2\n"), "");
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # the first face\n").find("bad face index '#'"),
            std::string::npos);
}

// parse_obj: the same records from memory; CRLF line ends, signs, exponents, a fanned polygon,
// and numbers read the same whatever the program's locale.
TEST(ObjFiles, ParsedFromTextAndLocaleIndependent) {
  const std::string text = "v 0 0 0\r\nv +1.5e-1 0 0\r\nv 0.15 0.15 -0\r\nv 0 1.5E-1 0\r\n\tf 1 2 3 -1\r\n";
  const TriangleMesh m = parse_obj(text, "quad");
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_DOUBLE_EQ(m.vertices[1][0], 0.15);
  EXPECT_DOUBLE_EQ(m.vertices[3][1], 0.15);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
  for (const auto& [bad, message] : {std::pair<const char*, const char*>{"v 1 2\n", "mem:1: a vertex needs 3"},
                                     {"v 1 2 +-3\n", "mem:1: bad vertex coordinate '+-3'"},
                                     {"v 1 2 3\nv 0 1 0\nv 1 1 1\nf 1 2 +-3\n", "mem:4: bad face index '+-3'"}}) {
    try {
      parse_obj(bad, "mem");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  // A decimal-comma locale, where installed, changes nothing (strtod would read "0.15" as 0).
  const char* locales[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"};
  const std::string before = std::setlocale(LC_NUMERIC, nullptr);
  for (const char* name : locales) {
    if (std::setlocale(LC_NUMERIC, name) == nullptr) continue;
    const TriangleMesh again = parse_obj(text, "quad");
    std::setlocale(LC_NUMERIC, before.c_str());
    EXPECT_DOUBLE_EQ(again.vertices[1][0], 0.15) << name;
    break;
  }
}

// Text readers refuse what is not a regular file (a device would never end) and files over
// their limit (a sparse file: nothing is read), naming the file.
TEST(ObjFiles, ReadersRefuseDevicesDirectoriesAndHugeFiles) {
  const auto error_of = [](auto&& read) {
    try {
      read();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of([] { load_obj("/dev/zero"); }).find("/dev/zero: not a regular file"), std::string::npos);
  EXPECT_NE(error_of([] { load_scene("/dev/zero"); }).find("not a regular file (scene file expected)"),
            std::string::npos);
  const std::string dir = test::temp_path("a_directory");
  std::filesystem::create_directories(dir);
  EXPECT_NE(error_of([&] { load_planning_scene(dir); }).find("not a regular file"), std::string::npos);
  const std::string fifo = test::temp_path("a_fifo.obj");  // opening it must not wait for a writer
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { load_obj(fifo); }).find("a_fifo.obj: not a regular file"), std::string::npos);
  std::filesystem::remove(fifo);
  const std::string huge = test::temp_path("huge.obj");
  std::ofstream(huge) << "v 0 0 0\n";
  std::filesystem::resize_file(huge, std::uintmax_t{257} << 20);
  const std::string e = error_of([&] { load_obj(huge); });
  EXPECT_NE(e.find("huge.obj: OBJ file of 257.0 MiB, more than the limit of 256 MiB"), std::string::npos) << e;
  std::filesystem::remove(huge);
}

}  // namespace
}  // namespace pushgn
