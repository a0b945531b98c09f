// Eigen views of the public array types (private to the runtime).
#pragma once

#include <Eigen/Core>

#include "pushgn/types.hpp"

namespace pushgn::detail {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

inline Eigen::Map<const Eigen::Vector3d> view(const Vec3& v) { return Eigen::Map<const Eigen::Vector3d>(v.data()); }
inline Eigen::Map<Eigen::Vector3d> view(Vec3& v) { return Eigen::Map<Eigen::Vector3d>(v.data()); }
inline Eigen::Map<const RowMat3> view(const Mat3& m) { return Eigen::Map<const RowMat3>(m.data()); }
inline Eigen::Map<RowMat3> view(Mat3& m) { return Eigen::Map<RowMat3>(m.data()); }

}  // namespace pushgn::detail
