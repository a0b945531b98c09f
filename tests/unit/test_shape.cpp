// The shape module against shape-independent facts: a closed outward surface whose volume (by the
// divergence theorem) is volume(), heights and radii read off the support points, footprints that
// hold every projected support point. Each case runs for every shape kind's sample objects.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "pushgn/geometry.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/io.hpp"
#include "pushgn/model.hpp"
#include "pushgn/shape.hpp"

namespace pushgn {
namespace {

Mat3 rotation_xyz(double ax, double ay, double az) {
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay), cz = std::cos(az),
               sz = std::sin(az);
  // Rz * Ry * Rx
  return {cz * cy,
          cz * sy * sx - sz * cx,
          cz * sy * cx + sz * sx,
          sz * cy,
          sz * sy * sx + cz * cx,
          sz * sy * cx - cz * sx,
          -sy,
          cy * sx,
          cy * cx};
}

// Standing, tilted and lying cylinders.
std::vector<Object> cylinders() {
  std::vector<Object> out;
  const Vec3 angles[] = {{0, 0, 0}, {0, 0, 1.1}, {0.4, 0.2, -0.5}, {1.5707963267948966, 0, 0.3}};
  int k = 0;
  for (const Vec3& rh : {Vec3{0.03, 0.2, 0}, Vec3{0.06, 0.05, 0}}) {
    for (const Vec3& a : angles) {
      Object o;
      o.shape = ShapeKind::cylinder;
      o.size = {2 * rh[0], 2 * rh[0], rh[1]};
      o.rotation = rotation_xyz(a[0], a[1], a[2]);
      o.position = {-0.1 * k, 0.05 * k, 0.3};
      out.push_back(o);
      ++k;
    }
  }
  return out;
}

std::vector<Object> boxes() {
  std::vector<Object> out;
  const Vec3 sizes[] = {{0.1, 0.1, 0.1}, {0.2, 0.05, 0.08}, {0.03, 0.3, 0.12}};
  const Vec3 angles[] = {{0, 0, 0}, {0, 0, 0.7}, {0.3, -0.4, 2.0}, {1.5707963267948966, 0, 0.2}};
  int k = 0;
  for (const Vec3& s : sizes) {
    for (const Vec3& a : angles) {
      Object o;
      o.shape = ShapeKind::box;
      o.size = s;
      o.rotation = rotation_xyz(a[0], a[1], a[2]);
      o.position = {0.1 * k, -0.05 * k, 0.2};
      out.push_back(o);
      ++k;
    }
  }
  return out;
}

// Every shape kind's samples.
std::vector<Object> samples() {
  std::vector<Object> out = boxes();
  for (const Object& c : cylinders()) out.push_back(c);
  return out;
}

// How much a circumscribing polygon of kCylinderSides sides grows a radius.
const double kGrow = 1 / std::cos(3.14159265358979323846 / kCylinderSides);

TEST(Shape, BoxCornersAreTheCentrePlusHalfEdgesAlongItsAxes) {
  for (const Object& o : boxes()) {
    const SupportPoints p = support_points(o);
    ASSERT_EQ(p.count, 8);
    for (int i = 0; i < 8; ++i) {
      const Vec3 local{(i & 1 ? 0.5 : -0.5) * o.size[0], (i & 2 ? 0.5 : -0.5) * o.size[1],
                       (i & 4 ? 0.5 : -0.5) * o.size[2]};
      const Object corner = from_frame({o.rotation, o.position}, Object{"", local, {}, {}});
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.points[i][k], corner.position[k], 1e-15);
    }
  }
}

TEST(Shape, SurfaceIsClosedOutwardAndEnclosesTheVolume) {
  for (const Object& o : samples()) {
    const SupportPoints p = support_points(o);
    const auto triangles = surface_triangles(o);
    ASSERT_FALSE(triangles.empty());
    // Closed and consistently oriented: every directed edge appears once, its reverse once.
    std::map<std::pair<int, int>, int> edges;
    double enclosed = 0;
    for (const auto& t : triangles) {
      for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
      const Vec3& a = p.points[t[0]];
      const Vec3& b = p.points[t[1]];
      const Vec3& c = p.points[t[2]];
      const Vec3 u{a[0] - o.position[0], a[1] - o.position[1], a[2] - o.position[2]};
      const Vec3 v{b[0] - o.position[0], b[1] - o.position[1], b[2] - o.position[2]};
      const Vec3 w{c[0] - o.position[0], c[1] - o.position[1], c[2] - o.position[2]};
      // Signed volume of the tetrahedron (centre, a, b, c): positive when the triangle faces away.
      const double tet = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                          u[2] * (v[0] * w[1] - v[1] * w[0])) /
                         6;
      EXPECT_GT(tet, 0) << "a triangle faces inwards";
      enclosed += tet;
    }
    for (const auto& [e, n] : edges) {
      EXPECT_EQ(n, 1);
      EXPECT_EQ(edges.count({e.second, e.first}), 1u) << "an open edge";
    }
    if (o.shape == ShapeKind::box) {
      EXPECT_NEAR(enclosed, volume(o), 1e-12 * (1 + volume(o)));
    } else {  // a circumscribing prism: more than the solid, by the polygon's area over the disc's
      const double n = kCylinderSides, pi = 3.14159265358979323846;
      EXPECT_NEAR(enclosed / volume(o), n * std::tan(pi / n) / pi, 1e-9);
    }
  }
}

TEST(Shape, CylinderPolygonsCircumscribeItsEndFaces) {
  for (const Object& o : cylinders()) {
    const SupportPoints p = support_points(o);
    ASSERT_EQ(p.count, 2 * kCylinderSides);
    const double r = o.size[0] / 2, h = o.size[2] / 2;
    const Vec3 axis{o.rotation[2], o.rotation[5], o.rotation[8]};
    for (int i = 0; i < p.count; ++i) {
      const Vec3 d{p.points[i][0] - o.position[0], p.points[i][1] - o.position[1], p.points[i][2] - o.position[2]};
      const double along = d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2];
      const double radial = std::sqrt(std::max(0.0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - along * along));
      EXPECT_NEAR(along, i < kCylinderSides ? -h : h, 1e-12);
      EXPECT_NEAR(radial, r * kGrow, 1e-12);
    }
    EXPECT_NEAR(volume(o), 3.14159265358979323846 * r * r * 2 * h, 1e-15);
    EXPECT_NEAR(bounding_radius(o), std::hypot(r, h), 1e-15);
  }
}

TEST(Shape, HeightAndRadiusAreTheSupportPointsExtremes) {
  for (const Object& o : boxes()) {
    const SupportPoints p = support_points(o);
    double lowest = 1e9, farthest = 0;
    for (int i = 0; i < p.count; ++i) {
      lowest = std::min(lowest, p.points[i][2]);
      farthest = std::max(farthest, std::hypot(p.points[i][0] - o.position[0], p.points[i][1] - o.position[1],
                                               p.points[i][2] - o.position[2]));
    }
    EXPECT_NEAR(resting_height(o), o.position[2] - lowest, 1e-15);
    EXPECT_NEAR(bounding_radius(o), farthest, 1e-15);
  }
}

TEST(Shape, CylinderRestingHeightIsTheSolidsHalfExtent) {
  // Standing: h / 2; lying: r; tilted: between the support points' extent and the polygons' growth.
  Object o;
  o.shape = ShapeKind::cylinder;
  o.size = {0.08, 0.08, 0.2};
  EXPECT_DOUBLE_EQ(resting_height(o), 0.1);
  o.rotation = {0, 0, 1, 0, 1, 0, -1, 0, 0};  // axis along world x
  EXPECT_DOUBLE_EQ(resting_height(o), 0.04);
  for (const Object& c : cylinders()) {
    const SupportPoints p = support_points(c);
    double lowest = 1e9;
    for (int i = 0; i < p.count; ++i) lowest = std::min(lowest, p.points[i][2]);
    const double polygon = c.position[2] - lowest;  // the circumscribing prism's half extent
    EXPECT_LE(resting_height(c), polygon + 1e-12);
    EXPECT_GE(resting_height(c) * kGrow, polygon - 1e-12);
  }
}

TEST(Shape, FootprintIsConvexCounterClockwiseAndHoldsTheOutline) {
  for (const Object& o : samples()) {
    const Footprint f = footprint(o);
    ASSERT_GE(f.count, 3);
    for (int i = 0; i < f.count; ++i) {
      const Point2& a = f.vertices[i];
      const Point2& b = f.vertices[(i + 1) % f.count];
      const Point2& c = f.vertices[(i + 2) % f.count];
      EXPECT_GT((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]), 0) << "not strictly convex, ccw";
    }
    const TableOutline outline = table_outline(o);
    ASSERT_EQ(outline.count, support_points(o).count);
    for (const Point2& q : outline.view()) {
      // Inside or on the boundary, up to rounding: the gap of a point-sized footprint is <= 0.
      Footprint point;
      point.vertices[0] = q;
      point.count = 1;
      EXPECT_LE(footprint_gap(point, f), 1e-12);
    }
  }
}

TEST(Shape, StandingCylinderFootprintContainsItsDiscAndLittleMore) {
  Object o;
  o.shape = ShapeKind::cylinder;
  o.size = {0.1, 0.1, 0.2};
  o.position = {0.3, -0.2, 0.1};
  const Footprint f = footprint(o);
  ASSERT_EQ(f.count, kCylinderSides);
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / 64;
    EXPECT_TRUE(footprint_contains(f, {0.3 + 0.05 * std::cos(a), -0.2 + 0.05 * std::sin(a)}));
    EXPECT_FALSE(
        footprint_contains(f, {0.3 + 0.05 * kGrow * 1.001 * std::cos(a), -0.2 + 0.05 * kGrow * 1.001 * std::sin(a)}));
  }
}

TEST(Shape, UprightBoxFootprintIsItsRectangle) {
  Object o;
  o.size = {0.2, 0.1, 0.3};
  o.position = {1, 2, 0.15};
  const Footprint f = footprint(o);
  ASSERT_EQ(f.count, 4);
  double area = 0;
  for (int i = 0; i < 4; ++i) {
    const Point2& a = f.vertices[i];
    const Point2& b = f.vertices[(i + 1) % 4];
    area += a[0] * b[1] - a[1] * b[0];
  }
  EXPECT_NEAR(area / 2, 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(resting_height(o), 0.15);
  EXPECT_TRUE(footprint_contains(f, {1.09, 2.04}));
  EXPECT_FALSE(footprint_contains(f, {1.11, 2.0}));
}

}  // namespace
}  // namespace pushgn

namespace pushgn {
namespace {

// Until the model and the JSON formats describe cylinders, each refuses one by name rather than read
// it as a box.
TEST(Shape, LayersThatKnowBoxesOnlyRefuseACylinderByName) {
  Object c;
  c.shape = ShapeKind::cylinder;
  c.size = {0.08, 0.08, 0.2};
  c.position = {0.4, 0, 0.1};
  Scene scene;
  scene.objects = {c};
  const Push push{{1, 0, 0}, {0.4, 0, 0.065}};
  // A model without shape inputs refuses it by name, never reads it as a box.
  Predictor boxes_only(Model(ModelParams::random(Architecture::paper(), 1)));
  try {
    std::vector<Scene> out;
    boxes_only.predict(scene, {&push, 1}, out);
    ADD_FAILURE() << "a box-only model predicted a cylinder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("object 0 is a cylinder, and the model reads boxes only"), std::string::npos)
        << e.what();
  }
  // One with shape inputs predicts it, as a cylinder of the same size.
  Architecture shapes = Architecture::paper();
  shapes.set_shape_inputs(true);
  Predictor either(Model(ModelParams::random(shapes, 1)));
  std::vector<Scene> predicted;
  either.predict(scene, {&push, 1}, predicted);
  const Scene& after = predicted[0];
  EXPECT_EQ(after.objects[0].shape, ShapeKind::cylinder);
  EXPECT_EQ(after.objects[0].size, c.size);
  validate_object(c, "c");  // a valid cylinder
  c.size[1] = 0.09;
  try {
    validate_object(c, "c");
    ADD_FAILURE() << "a cylinder of two diameters";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("diameter"), std::string::npos) << e.what();
  }
  c.size[1] = c.size[0];
  c.shape = static_cast<ShapeKind>(9);
  EXPECT_THROW(validate_object(c, "c"), Error);
  EXPECT_STREQ(shape_name(ShapeKind::cylinder), "cylinder");
}

}  // namespace
}  // namespace pushgn
