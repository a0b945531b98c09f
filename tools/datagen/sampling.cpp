// Rejection sampling of boxes and pushes; every draw comes from the scene's Rng in a fixed order.
#include "datagen/sampling.hpp"

#include <cmath>
#include <numbers>

#include "datagen/planar.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/shape.hpp"

namespace pushgn::datagen {
namespace {

constexpr int kPlacementAttempts = 1000;  // per box, before the whole scene is redrawn
constexpr int kSceneAttempts = 100;
constexpr int kPushAttempts = 10000;

double draw(const std::optional<Range>& range, double fixed, Rng& rng) {
  return range ? rng.uniform(range->lo, range->hi) : fixed;
}

Mat3 yaw_rotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

// The box axis closest to world up (the canonical frame's choice); the other two span the footprint.
int up_axis(const Object& box) { return std::abs(canonical_axes(box).a[2]) - 1; }

// A box resting on face `face` of its 4 side faces before its yaw: its own x (faces 0, 1) or y
// (faces 2, 3) axis up or down. Columns are the box axes in world coordinates.
Mat3 side_face_rotation(int face) {
  switch (face) {
    case 0:
      return {0, 0, -1, 0, 1, 0, 1, 0, 0};  // +x up, z along -x
    case 1:
      return {0, 0, 1, 0, 1, 0, -1, 0, 0};  // -x up, z along +x
    case 2:
      return {1, 0, 0, 0, 0, -1, 0, 1, 0};  // +y up, z along -y
    default:
      return {1, 0, 0, 0, 0, 1, 0, -1, 0};  // -y up, z along +y
  }
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return out;
}

}  // namespace

ScenePhysics draw_physics(const GeneratorConfig& c, Rng& rng) {
  ScenePhysics p;
  p.timestep = c.physics.timestep;
  p.pusher = c.pusher;
  p.elliptic_cones = c.physics.elliptic_cones;
  p.friction = draw(c.randomization.friction, c.physics.friction, rng);
  p.density = draw(c.randomization.density, c.physics.density, rng);
  p.pusher.width = draw(c.randomization.pusher_width, c.pusher.width, rng);
  p.pusher.depth = draw(c.randomization.pusher_depth, c.pusher.depth, rng);
  return p;
}

namespace {

// One object's draw of a placement try: its kind, size and orientation, and its centre on the table
// (docs/datagen.md: the draw order keeps every box-only generation's stream).
Object draw_object(const SceneParams& scene, Rng& rng) {
  Object o;
  const bool cylinder = scene.cylinders > 0 && rng.uniform(0, 1) < scene.cylinders;
  if (!cylinder) {
    for (double& s : o.size) s = rng.uniform(scene.size.lo, scene.size.hi);
    const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double x = rng.uniform(-scene.region_x / 2, scene.region_x / 2);
    const double y = rng.uniform(-scene.region_y / 2, scene.region_y / 2);
    // Drawn only when asked for, so that every other generation keeps its random stream.
    Mat3 face{1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (scene.off_base > 0 && rng.uniform(0, 1) < scene.off_base) {
      face = side_face_rotation(static_cast<int>(rng.integer(0, 3)));
    }
    o.rotation = multiply(yaw_rotation(yaw), face);
    o.position = {x, y, 0};
  } else {
    o.shape = ShapeKind::cylinder;
    const double r = rng.uniform(scene.cylinder_radius.lo, scene.cylinder_radius.hi);
    const double h = rng.uniform(scene.cylinder_height.lo, scene.cylinder_height.hi);
    o.size = {2 * r, 2 * r, h};
    const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double x = rng.uniform(-scene.region_x / 2, scene.region_x / 2);
    const double y = rng.uniform(-scene.region_y / 2, scene.region_y / 2);
    // The lying draw is made whatever h and r are, so that the stream does not depend on them.
    const bool lying = scene.lying > 0 && rng.uniform(0, 1) < scene.lying && h >= 2 * r;
    o.rotation = yaw_rotation(yaw);
    if (lying) {
      // Rz(yaw) Ry(pi/2) Rz(spin): the axis horizontal along (cos yaw, sin yaw); the spin about the
      // axis means nothing physically and varies the description, as off-base boxes do.
      const double spin = rng.uniform(-std::numbers::pi, std::numbers::pi);
      const Mat3 on_side{0, 0, 1, 0, 1, 0, -1, 0, 0};
      o.rotation = multiply(yaw_rotation(yaw), multiply(on_side, yaw_rotation(spin)));
    }
    o.position = {x, y, 0};
  }
  o.position[2] = resting_height(o);
  return o;
}

// A point uniform in the target's footprint at rest, from two draws: a box's two axes other than the
// (nearly) vertical one, in its own frame; a standing cylinder's disc; a lying cylinder's h x 2r
// rectangle about its horizontal axis.
Point2 endpoint_in_footprint(const Object& t, Rng& rng) {
  switch (t.shape) {
    case ShapeKind::box:
      break;
    case ShapeKind::cylinder: {
      const double u1 = rng.uniform(0, 1), u2 = rng.uniform(0, 1);
      const double r = t.size[0] / 2;
      if (std::abs(t.rotation[8]) >= std::numbers::sqrt2 / 2) {  // standing: the axis within 45 degrees of up
        const double rho = r * std::sqrt(u1), angle = 2 * std::numbers::pi * u2;
        return {t.position[0] + rho * std::cos(angle), t.position[1] + rho * std::sin(angle)};
      }
      const double n = std::hypot(t.rotation[2], t.rotation[5]);
      const double ax = t.rotation[2] / n, ay = t.rotation[5] / n;  // the axis on the table
      const double along = (u1 - 0.5) * t.size[2], across = (u2 - 0.5) * t.size[0];
      return {t.position[0] + ax * along - ay * across, t.position[1] + ay * along + ax * across};
    }
  }
  const int up = up_axis(t);
  const int a = (up + 1) % 3, b = (up + 2) % 3;
  const double u = rng.uniform(-0.5, 0.5) * t.size[a], v = rng.uniform(-0.5, 0.5) * t.size[b];
  return {t.position[0] + t.rotation[a] * u + t.rotation[b] * v,
          t.position[1] + t.rotation[3 + a] * u + t.rotation[3 + b] * v};
}

}  // namespace

std::vector<Object> sample_objects(const SceneParams& scene, Rng& rng) {
  const auto n = static_cast<int>(rng.integer(scene.min_objects, scene.max_objects));
  for (int attempt = 0; attempt < kSceneAttempts; ++attempt) {
    std::vector<Object> objects;
    std::vector<Footprint> footprints;
    for (int i = 0; i < n; ++i) {
      for (int tries = 0; tries < kPlacementAttempts; ++tries) {
        const Object o = draw_object(scene, rng);
        // Touching counts as overlap.
        const Footprint f = footprint(o);
        bool free = true;
        for (const Footprint& other : footprints) free = free && footprint_gap(f, other) > 0;
        if (!free) continue;
        objects.push_back(o);
        footprints.push_back(f);
        break;
      }
      if (static_cast<int>(objects.size()) != i + 1) break;
    }
    if (static_cast<int>(objects.size()) == n) return objects;
  }
  throw Error("cannot place " + std::to_string(n) + " objects without overlap in a " + std::to_string(scene.region_x) +
              " x " + std::to_string(scene.region_y) + " m region; enlarge --region");
}

PlannedPush plan_push(const std::vector<Object>& objects, const PusherParams& pusher, Rng& rng) {
  const double centre_height = pusher.clearance + pusher.height / 2;
  for (int attempt = 0; attempt < kPushAttempts; ++attempt) {
    PlannedPush p;
    p.target = static_cast<std::uint32_t>(rng.integer(0, objects.size() - 1));
    const Object& t = objects[p.target];
    const Point2 c = endpoint_in_footprint(t, rng);
    const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const Vec3 d{std::cos(yaw), std::sin(yaw), 0};
    const Vec3 e{c[0], c[1], centre_height};
    p.push = {d, e};
    // Nearest point of the target's footprint along d, relative to e.
    double near = 0;
    const TableOutline target_outline = table_outline(t);  // named: view() points into it
    for (const Point2& c : target_outline.view()) near = std::min(near, (c[0] - e[0]) * d[0] + (c[1] - e[1]) * d[1]);
    const double back = near - pusher.approach - pusher.depth / 2;
    p.start = {e[0] + d[0] * back, e[1] + d[1] * back, centre_height};
    // The pusher's footprint at the start must be clear of every object (projected outlines).
    bool clear = true;
    for (const Object& o : objects) {
      const TableOutline outline = table_outline(o);
      const auto extent = strip_extent(outline.view(), {p.start[0], p.start[1]}, {d[0], d[1]}, pusher.width / 2);
      if (extent && extent->lo <= pusher.depth / 2 && extent->hi >= -pusher.depth / 2) clear = false;
    }
    if (clear) return p;
  }
  throw Error("no collision-free pusher start found after 10000 attempts (objects crowd every approach)");
}

}  // namespace pushgn::datagen
