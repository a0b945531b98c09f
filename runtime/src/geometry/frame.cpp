// Push frame and rotation helpers.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/eigen_view.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"

namespace pushgn {

using detail::RowMat3;
using detail::view;

Frame push_frame(const Push& push) {
  const Push p = validated_push(push, "push");
  Frame f;
  const double dx = p.direction[0], dy = p.direction[1];
  // Columns are the frame axes in world coordinates: x = d, y = z x d = (-dy, dx, 0), z = up.
  f.rotation = {dx, -dy, 0, dy, dx, 0, 0, 0, 1};
  f.origin = p.endpoint;
  return f;
}

Object to_frame(const Frame& frame, const Object& world) {
  Object local = world;
  const auto r = view(frame.rotation);
  view(local.position) = r.transpose() * (view(world.position) - view(frame.origin));
  view(local.rotation) = r.transpose() * view(world.rotation);
  return local;
}

Object from_frame(const Frame& frame, const Object& local) {
  Object world = local;
  const auto r = view(frame.rotation);
  view(world.position) = r * view(local.position) + view(frame.origin);
  view(world.rotation) = r * view(local.rotation);
  return world;
}

Object mirrored_across_push(const Frame& push_frame, const Object& world) {
  Object local = to_frame(push_frame, world);
  // (M R M)_ij = m_i m_j R_ij: the entries with exactly one index 1 change sign.
  local.position[kMirroredPositionEntry] = -local.position[kMirroredPositionEntry];
  for (int i : kMirroredRotationEntries)
    local.rotation[static_cast<std::size_t>(i)] = -local.rotation[static_cast<std::size_t>(i)];
  return from_frame(push_frame, local);
}

Object moved_on_table(const Object& o, double dx, double dy, double yaw) {
  Object out = o;
  out.position[0] += dx;
  out.position[1] += dy;
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (int col = 0; col < 3; ++col) {  // rows 0 and 1 of Rz(yaw) R; row 2 unchanged
    out.rotation[col] = c * o.rotation[col] - s * o.rotation[3 + col];
    out.rotation[3 + col] = s * o.rotation[col] + c * o.rotation[3 + col];
  }
  return out;
}

Mat3 nearest_rotation(const Mat3& m) {
  if (!view(m).allFinite()) throw Error("nearest_rotation: matrix has a non-finite entry");
  const Eigen::JacobiSVD<RowMat3> svd(RowMat3(view(m)), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const RowMat3 u = svd.matrixU();
  const RowMat3 v = svd.matrixV();
  // Flip the axis of the smallest singular value if U V^T would be a reflection.
  Eigen::Vector3d d(1, 1, (u * v.transpose()).determinant() < 0 ? -1 : 1);
  Mat3 out;
  view(out) = u * d.asDiagonal() * v.transpose();
  return out;
}

double orthonormality_error(const Mat3& r) {
  const RowMat3 m = view(r);
  return (m.transpose() * m - RowMat3::Identity()).cwiseAbs().maxCoeff();
}

double rotation_angle(const Mat3& a, const Mat3& b) {
  const double c = 0.5 * ((view(a).transpose() * view(b)).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double determinant(const Mat3& m) { return view(m).determinant(); }

Mat3 turned_to_axis(const Mat3& r, const Vec3& axis) {
  const Eigen::Vector3d from = view(r).col(2).normalized();
  const Eigen::Vector3d to = Eigen::Vector3d(axis[0], axis[1], axis[2]).normalized();
  // FromTwoVectors is Rodrigues' smallest rotation; antiparallel vectors get a half turn.
  const RowMat3 turn(Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix());
  Mat3 out;
  view(out) = turn * view(r);
  return out;
}

double orientation_change(const Object& before, const Object& after) {
  if (before.shape == ShapeKind::cylinder) {
    const double c = std::abs(view(before.rotation).col(2).normalized().dot(view(after.rotation).col(2).normalized()));
    return std::acos(std::clamp(c, 0.0, 1.0));
  }
  return rotation_angle(before.rotation, after.rotation);
}

}  // namespace pushgn
