// Row-wise y += x with the sums quantised per row (rows.hpp), portable C++: the two kernels it
// fuses, one after the other; the reference of the SIMD kernel.
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

void f32_vadd_u8_quant__scalar(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                               std::size_t x_stride, float* y, std::size_t y_stride, std::uint8_t* q,
                               std::size_t q_stride, float* row_scale) {
  f32_vadd__scalar(rows, cols, x, x_stride, y, y_stride);
  f32_u8_quant__scalar(rows, cols, padded_cols, y, y_stride, false, q, q_stride, row_scale);
}

}  // namespace pushgn::kernels
