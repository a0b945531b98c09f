// Row-wise y += x, portable C++.
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

void f32_vadd__scalar(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                      std::size_t y_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < cols; ++c) y[i * y_stride + c] += x[i * x_stride + c];
  }
}

}  // namespace pushgn::kernels
