// DenseOps with Eigen products: the reference every fast path is tested against (float, double).
#pragma once

#include "trainer/native/dense_ops.hpp"

namespace pushgn::train::native {

template <class T>
class EigenDense final : public DenseOps<T> {
 public:
  void forward(std::size_t rows, std::size_t in, std::size_t out, const T* x, std::size_t ldx, const T* w,
               std::size_t ldw, const T* bias, T* y, std::size_t ldy, bool accumulate) override;
  void backward_data(std::size_t rows, std::size_t in, std::size_t out, const T* dy, std::size_t lddy, const T* w,
                     std::size_t ldw, T* dx, std::size_t lddx, bool accumulate) override;
  void backward_weight(std::size_t rows, std::size_t in, std::size_t out, const T* dy, std::size_t lddy, const T* x,
                       std::size_t ldx, T* dw, std::size_t lddw) override;
};

extern template class EigenDense<float>;
extern template class EigenDense<double>;

}  // namespace pushgn::train::native
