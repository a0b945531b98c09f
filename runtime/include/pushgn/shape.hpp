// Shapes: the geometry of an object, derived in one place from its description (docs/architecture.md,
// "Shapes"). Every layer that needs an object's hull, outline on the table, surface, height or volume
// asks here; no caller computes a box's corners itself.
//
//   pushgn::Object box{"crate", {0.4, 0.0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.2, 0.1, 0.1}};
//   pushgn::Footprint f = pushgn::footprint(box);        // a 0.2 x 0.1 m rectangle, counter-clockwise
//   double z = pushgn::resting_height(box);              // 0.05: the centre height when on the table
//
// An object is a box or a cylinder (ShapeKind in types.hpp); Object::size is the kind's dimensions,
// always its bounding box in its own frame (a cylinder: (2r, 2r, h), its axis the object's z). A new
// convex shape is one new ShapeKind case in src/geometry/shape.cpp (its support points, surface
// triangles, heights, radius and volume), so that footprints, gaps, Embree meshes and pictures follow
// without a branch in a caller. Round shapes are described by circumscribing polygons
// (kCylinderSides sides), so footprints and meshes contain the solid: conservative by at most
// r (1 / cos(pi / 16) - 1), 1.2 mm at r = 6 cm.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// A point on the table plane (world x, y), metres.
using Point2 = std::array<double, 2>;

// The sides of the regular polygons that circumscribe a cylinder's end faces.
inline constexpr int kCylinderSides = 16;

// The most support points a shape has (a cylinder: two polygons).
inline constexpr int kMaxSupportPoints = 2 * kCylinderSides;

// The vertices of a convex polyhedron that is (a box) or contains (a round shape) the solid.
struct SupportPoints {
  std::array<Vec3, kMaxSupportPoints> points{};
  int count = 0;
};

// The support points of an object in world coordinates; a box's 8 corners, index bit 0/1/2 = +x/+y/+z
// side of its own axes; a cylinder's polygon at its -z end, then at its +z end, each counter-clockwise
// about its axis from the object's +x.
SupportPoints support_points(const Object& object);

// The support points projected on the table (world x, y), in support_points' order.
struct TableOutline {
  std::array<Point2, kMaxSupportPoints> points{};
  int count = 0;
  std::span<const Point2> view() const { return {points.data(), static_cast<std::size_t>(count)}; }
};

// The support points of an object projected on the table; their convex hull is its footprint.
TableOutline table_outline(const Object& object);

// The triangles of an object's surface over its support points (indices into support_points),
// counter-clockwise seen from outside; a box's 12, a cylinder's 4 kCylinderSides - 4.
std::span<const std::array<int, 3>> surface_triangles(const Object& object);

// The convex hull of an object projected on the table, counter-clockwise (a rectangle for an
// upright box, up to a hexagon for a tilted one).
struct Footprint {
  std::array<Point2, kMaxSupportPoints> vertices{};
  int count = 0;
};

// The footprint of an object.
Footprint footprint(const Object& object);

// Signed distance between two footprints: the gap (>= 0) when they are apart, minus the
// penetration depth when they overlap (exact for convex polygons).
double footprint_gap(const Footprint& a, const Footprint& b);

// Whether point p lies inside or on the footprint.
bool footprint_contains(const Footprint& f, const Point2& p);

// Half the solid's vertical extent: the height of its centre above the table when it rests on it.
double resting_height(const Object& object);

// The radius of the smallest sphere about the object's centre that contains the solid.
double bounding_radius(const Object& object);

// The solid's volume (m^3).
double volume(const Object& object);

}  // namespace pushgn
#pragma GCC visibility pop
