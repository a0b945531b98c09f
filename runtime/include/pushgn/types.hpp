// Scene, object and push: the plain value types every pushgn interface speaks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

// The kind of solid an object is (pushgn/shape.hpp has its geometry); its dimensions are Object::size.
enum class ShapeKind : std::uint8_t {
  box = 0,       // size: full edge lengths along the object's x, y, z axes
  cylinder = 1,  // size: (2r, 2r, h), diameter twice (equal), then the height along its axis, the object's z
};
inline constexpr ShapeKind kLastShapeKind = ShapeKind::cylinder;

// "box" or "cylinder".
const char* shape_name(ShapeKind shape);

// One object on the table. World frame: z up, table top at z = 0, metres.
struct Object {
  std::string name;                          // optional; empty when unnamed
  Vec3 position{};                           // centre
  Mat3 rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // world-from-object
  Vec3 size{};                               // the shape's dimensions in its own frame (a box: edge lengths)
  ShapeKind shape = ShapeKind::box;
  // What is known of its material (docs/model.md, "Material inputs"); empty: unknown. Models with
  // material inputs read them, others ignore them.
  std::optional<double> friction{};  // sliding friction coefficient, in (0, 5]
  std::optional<double> mass{};      // kg, in (0, 10000]
};

// An ordered set of objects; the order is the node order of the graph.
struct Scene {
  std::vector<Object> objects;
};

// How messages and pictures name object `index` of a scene: its name, or "#index" when unnamed.
std::string object_label(const Scene& scene, std::size_t index);

// A straight push: the pusher moves along `direction` (unit, horizontal) and stops with
// its centre at `endpoint`.
struct Push {
  Vec3 direction{1, 0, 0};
  Vec3 endpoint{};
};

// The pusher: a box `width` across the push direction d, `depth` along it and `height` tall, its
// bottom `clearance` above the table; a push starts with its front face `approach` before the
// target's footprint (metres; the data generator's default pusher). A model with pusher inputs reads
// its width and depth (docs/model.md, "Pusher inputs"); the planner all of it (docs/planner.md).
struct Pusher {
  double width = 0.08, depth = 0.03, height = 0.12, clearance = 0.005, approach = 0.10;
  // Height of the pusher's centre, a push endpoint's z (0.065 m by default).
  double centre_z() const { return clearance + 0.5 * height; }
};

// Throws Error unless the width and depth a model reads are finite and in [0.001, 1] m (a
// millimetre to a metre), for every model; `what` names the source in the message.
void validate_pusher(const Pusher& pusher, const char* what = "pusher");

// One recorded push: the scene before, the push, and the scene after (same objects, same order).
struct PushRecord {
  Scene before;
  Push push;
  Scene after;
  long long scene_id = -1;       // optional "scene" key; -1 when absent
  std::optional<Pusher> pusher;  // optional "pusher" key: the width and depth of the pusher that made the push
};

// The single exception type of the C++ API; what() names the problem.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pushgn
#pragma GCC visibility pop
