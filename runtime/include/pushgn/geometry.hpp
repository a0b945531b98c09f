// The push frame (origin at the push endpoint, x along the push, z up) and rotation helpers.
#pragma once

#include <array>
#include <cstdint>

#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// Rigid transform x_world = rotation * x_local + origin; rotation row-major.
struct Frame {
  Mat3 rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 origin{};
};

// The push frame of `push`: origin e, x = d, z = world up, y = z x d. Throws Error unless d is
// horizontal and non-zero (it is normalised).
Frame push_frame(const Push& push);

// Expresses a world-frame object in `frame` (position and rotation; size unchanged).
Object to_frame(const Frame& frame, const Object& world);

// Inverse of to_frame: a frame-local object back in world coordinates.
Object from_frame(const Frame& frame, const Object& local);

// The push frame mirrored across its x axis (y -> -y) changes the sign of the position's y and of
// the rotation entries (i, j) with exactly one of i, j the y axis: (0,1), (1,0), (1,2), (2,1),
// row-major. The one statement of it: mirror averaging and the trainer's augmentation use it.
inline constexpr int kMirroredPositionEntry = 1;
inline constexpr int kMirroredRotationEntries[] = {1, 3, 5, 7};
// The mirror image of a world-frame object across the vertical plane through the push line (push
// frame y -> -y), with its own y axis negated so that it stays a right-handed box (a box is its
// own mirror image; the size is unchanged): R -> M R M in the push frame, M = diag(1, -1, 1).
// Mirroring twice gives the object back (up to rounding). The push is its own mirror image.
Object mirrored_across_push(const Frame& push_frame, const Object& world);

// `o` moved by (dx, dy) on the table and turned by `yaw` radians about the vertical through its
// centre (rotation Rz(yaw) R): a planar change of pose that keeps the box on its face.
Object moved_on_table(const Object& o, double dx, double dy, double yaw);

// A relabelling of a box's axes, one of the 24 proper signed permutations: axis j of the
// relabelled box is sign(a[j]) times axis |a[j]| - 1 of the given one, and so is its size j
// (without the sign). {1, 2, 3} keeps the box as given.
struct AxisMap {
  std::array<std::int8_t, 3> a{1, 2, 3};
  bool operator==(const AxisMap&) const = default;
};

// The relabelling that puts a box, given in the push frame, into its canonical frame: z the axis
// closest to vertical, pointing up; x the longer footprint edge, towards +x (docs/model.md,
// "Canonical box frames", for the tie rules).
AxisMap canonical_axes(const Object& local);

// `o` with its axes relabelled by `map` (rotation R P, sizes permuted, position unchanged); exact.
Object relabel_axes(const Object& o, const AxisMap& map);

// A rotation of the relabelled box expressed in the axes of the box as given (R P^T); exact.
Mat3 unrelabel_rotation(const Mat3& relabelled, const AxisMap& map);

// The proper rotation (det = +1) nearest to m in the Frobenius norm, via SVD.
Mat3 nearest_rotation(const Mat3& m);

// Largest |(R^T R - I)_ij|; 0 for an exact rotation.
double orthonormality_error(const Mat3& r);

// Geodesic angle (radians) between two rotations: the angle of a^T b.
double rotation_angle(const Mat3& a, const Mat3& b);

// Determinant of a 3x3 row-major matrix.
double determinant(const Mat3& m);

// r turned by the smallest rotation that takes its z axis (third column) to the unit vector `axis`:
// a cylinder given its new axis keeps its spin about it (docs/model.md, "Shape inputs").
Mat3 turned_to_axis(const Mat3& r, const Vec3& axis);

// An object moved in a push if its centre travelled at least kMovedDistance (metres) or it turned by
// at least kMovedAngle (radians, 1 degree): datastats' rule, and the material estimator's.
inline constexpr double kMovedDistance = 1e-3;
inline constexpr double kMovedAngle = 0.017453292519943295;

// How far an object turned from `before` to `after` (radians): the rotation angle for a box, the
// angle between the axis lines for a cylinder (its spin about the axis means nothing).
double orientation_change(const Object& before, const Object& after);

}  // namespace pushgn
#pragma GCC visibility pop
