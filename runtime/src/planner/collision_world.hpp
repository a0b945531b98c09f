// The Embree scenes the pre-filters query: static obstacles (built once per Planner) and the
// movable objects (rebuilt once per plan call, re-committed for each predicted scene).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "planner/oriented_box.hpp"
#include "pushgn/planning_scene.hpp"

namespace pushgn::detail {

// First surface a ray meets.
struct RayHit {
  int object = -1;        // object index, or -1 for none
  double t = 0;           // distance along the ray
  bool backface = false;  // the ray met the inside of a surface (its origin is inside a closed mesh)
};

class CollisionWorld {
 public:
  // Builds the static obstacle scene; throws Error if Embree cannot start.
  explicit CollisionWorld(const Obstacles& obstacles);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  // Makes the objects of `scene` the movable geometry (new buffers only if the count changes).
  void set_objects(const Scene& scene);

  // Whether the solid box intersects any object (index returned) or -1.
  int box_hits_object(const OrientedBox& box) const;
  // Whether the solid box intersects a static obstacle.
  bool box_hits_obstacle(const OrientedBox& box) const;
  // The nearest object hit by up to 16 parallel rays origin + t dir, 0 <= t <= t_max (one packet).
  RayHit first_object_hit(std::span<const Vec3> origins, const Vec3& dir, double t_max) const;
  bool has_obstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgn::detail
