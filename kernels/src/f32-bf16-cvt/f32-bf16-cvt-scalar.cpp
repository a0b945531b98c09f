// fp32 to bf16 rows (round to nearest even), portable C++.
#include "pushgn/kernels/rows.hpp"
#include "scalar-bf16.hpp"

namespace pushgn::kernels {

void f32_bf16_cvt__scalar(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, bf16* out,
                          std::size_t out_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < cols; ++c) out[i * out_stride + c] = scalar::to_bf16(x[i * x_stride + c]);
  }
}

}  // namespace pushgn::kernels
