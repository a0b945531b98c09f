// Planning scenes: a scene's objects plus what the planner also needs to know (the viewer's frame,
// static obstacles, the reachable region), and the OBJ meshes obstacles may be (docs/planner.md).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgn/relations.hpp"  // ViewerFrame
#include "pushgn/shape.hpp"      // Point2
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// A triangle mesh (static obstacle), world frame, metres; triangles counter-clockwise seen
// from outside.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// The most vertices and triangles one obstacle mesh may have (an error beyond).
inline constexpr std::size_t kMaxMeshVertices = std::size_t{1} << 24;
inline constexpr std::size_t kMaxMeshTriangles = std::size_t{1} << 24;

// Parses Wavefront OBJ text (v and f lines; polygons are fanned into triangles; numbers read
// independently of the locale); `source` names it in errors. Throws Error naming the line of a
// bad record.
TriangleMesh parse_obj(std::string_view text, const std::string& source = "<obj>");
// Reads a Wavefront OBJ file as parse_obj; throws Error for a missing file, one that is not a
// regular file or one over 256 MiB.
TriangleMesh load_obj(const std::string& path);

// Static obstacles the planner must not push into (the model does not know them).
struct Obstacles {
  std::vector<Object> boxes;
  std::vector<TriangleMesh> meshes;
};

// Axis-aligned region of the table (world x, y) the pusher's start and end must lie in.
struct ReachRegion {
  Point2 min{-1.0, -1.0};
  Point2 max{1.0, 1.0};
};

// A scene file's objects plus its optional "frame", "obstacles" and "reachable" (docs/planner.md).
struct PlanningScene {
  Scene scene;
  ViewerFrame frame;
  Obstacles obstacles;
  std::optional<ReachRegion> reachable;
};

// Parses a planning-scene document; `source` names it in errors, `base_dir` resolves mesh paths.
PlanningScene parse_planning_scene(std::string_view text, const std::string& source = "<scene>",
                                   const std::string& base_dir = ".");
// Reads a planning-scene file (mesh paths relative to the file's folder).
PlanningScene load_planning_scene(const std::string& path);

}  // namespace pushgn
#pragma GCC visibility pop
