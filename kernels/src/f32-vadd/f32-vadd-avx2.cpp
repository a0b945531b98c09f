// Row-wise y += x, AVX2.
#include <immintrin.h>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__m256i lanes(std::size_t n) {
  const int count = n >= 8 ? 8 : static_cast<int>(n);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

}  // namespace

void f32_vadd__avx2(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                    std::size_t y_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float* xi = x + i * x_stride;
    float* yi = y + i * y_stride;
    for (std::size_t c = 0; c < cols; c += 8) {
      const __m256i m = lanes(cols - c);
      _mm256_maskstore_ps(yi + c, m, _mm256_add_ps(_mm256_maskload_ps(yi + c, m), _mm256_maskload_ps(xi + c, m)));
    }
  }
}

}  // namespace pushgn::kernels
