// Reference dense products as Eigen expressions on strided row-major maps.
#include "trainer/native/eigen_dense.hpp"

#include <Eigen/Core>

namespace pushgn::train::native {
namespace {

template <class T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using View = Eigen::Map<Matrix<T>, 0, Eigen::OuterStride<>>;
template <class T>
using ConstView = Eigen::Map<const Matrix<T>, 0, Eigen::OuterStride<>>;

template <class T>
ConstView<T> view(const T* p, std::size_t rows, std::size_t cols, std::size_t ld) {
  return ConstView<T>(p, Eigen::Index(rows), Eigen::Index(cols), Eigen::OuterStride<>(Eigen::Index(ld)));
}
template <class T>
View<T> view(T* p, std::size_t rows, std::size_t cols, std::size_t ld) {
  return View<T>(p, Eigen::Index(rows), Eigen::Index(cols), Eigen::OuterStride<>(Eigen::Index(ld)));
}

}  // namespace

template <class T>
void EigenDense<T>::forward(std::size_t rows, std::size_t in, std::size_t out, const T* x, std::size_t ldx, const T* w,
                            std::size_t ldw, const T* bias, T* y, std::size_t ldy, bool accumulate) {
  if (rows == 0) return;
  auto Y = view(y, rows, out, ldy);
  if (!accumulate) Y.setZero();
  Y.noalias() += view(x, rows, in, ldx) * view(w, out, in, ldw).transpose();
  if (bias != nullptr) {
    Y.rowwise() += Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>(bias, Eigen::Index(out));
  }
}

template <class T>
void EigenDense<T>::backward_data(std::size_t rows, std::size_t in, std::size_t out, const T* dy, std::size_t lddy,
                                  const T* w, std::size_t ldw, T* dx, std::size_t lddx, bool accumulate) {
  if (rows == 0) return;
  auto DX = view(dx, rows, in, lddx);
  if (!accumulate) DX.setZero();
  DX.noalias() += view(dy, rows, out, lddy) * view(w, out, in, ldw);
}

template <class T>
void EigenDense<T>::backward_weight(std::size_t rows, std::size_t in, std::size_t out, const T* dy, std::size_t lddy,
                                    const T* x, std::size_t ldx, T* dw, std::size_t lddw) {
  if (rows == 0) return;
  view(dw, out, in, lddw).noalias() += view(dy, rows, out, lddy).transpose() * view(x, rows, in, ldx);
}

template class EigenDense<float>;
template class EigenDense<double>;

}  // namespace pushgn::train::native
