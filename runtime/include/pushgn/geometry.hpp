// The push frame (origin at the push endpoint, x along the push, z up) and rotation helpers.
#pragma once

#include "pushgn/types.hpp"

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

// The proper rotation (det = +1) nearest to m in the Frobenius norm, via SVD.
Mat3 nearest_rotation(const Mat3& m);

// Largest |(R^T R - I)_ij|; 0 for an exact rotation.
double orthonormality_error(const Mat3& r);

// Geodesic angle (radians) between two rotations: the angle of a^T b.
double rotation_angle(const Mat3& a, const Mat3& b);

// Determinant of a 3x3 row-major matrix.
double determinant(const Mat3& m);

}  // namespace pushgn
