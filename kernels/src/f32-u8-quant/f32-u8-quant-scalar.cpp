// Rows to uint8 with a scale per row (rows.hpp), portable C++: the reference of the SIMD kernels.
#include <cmath>
#include <cstring>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

void f32_u8_quant__scalar(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                          std::size_t x_stride, bool nonnegative, std::uint8_t* q, std::size_t q_stride,
                          float* row_scale) {
  const float levels = nonnegative ? 255.0f : 127.0f, zero = nonnegative ? 0.0f : 128.0f;
  for (std::size_t i = 0; i < rows; ++i) {
    const float* in = x + i * x_stride;
    std::uint8_t* out = q + i * q_stride;
    float largest = 0.0f;
    for (std::size_t c = 0; c < cols; ++c) {
      const float v = nonnegative ? in[c] : std::abs(in[c]);
      largest = v > largest ? v : largest;
    }
    const float scale = largest > 0.0f ? largest / levels : 1.0f, inv = 1.0f / scale;
    row_scale[i] = scale;
    for (std::size_t c = 0; c < cols; ++c) {
      float r = std::nearbyint(in[c] * inv) + zero;
      r = !(r > 0.0f) ? 0.0f : (r > 255.0f ? 255.0f : r);
      out[c] = static_cast<std::uint8_t>(r);
    }
    if (padded_cols > cols) std::memset(out + cols, static_cast<int>(zero), padded_cols - cols);
  }
}

}  // namespace pushgn::kernels
