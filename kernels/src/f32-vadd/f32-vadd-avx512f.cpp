// Row-wise y += x, AVX-512F.
#include <immintrin.h>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

}  // namespace

void f32_vadd__avx512f(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                       std::size_t y_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float* xi = x + i * x_stride;
    float* yi = y + i * y_stride;
    for (std::size_t c = 0; c < cols; c += 16) {
      const __mmask16 m = lanes(cols - c);
      _mm512_mask_storeu_ps(yi + c, m,
                            _mm512_add_ps(_mm512_maskz_loadu_ps(m, yi + c), _mm512_maskz_loadu_ps(m, xi + c)));
    }
  }
}

}  // namespace pushgn::kernels
