// Segmented / gathered row sums, AVX2: 32 columns per pass held in registers while the segment's
// rows stream by.
#include <immintrin.h>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__m256i lanes(std::size_t n) {
  const int count = n >= 8 ? 8 : static_cast<int>(n);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

}  // namespace

void f32_segsum__avx2(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                      const std::int32_t* offsets, const std::int32_t* index, float* out, std::size_t out_stride) {
  for (std::size_t s = 0; s < segments; ++s) {
    float* o = out + s * out_stride;
    for (std::size_t c0 = 0; c0 < cols; c0 += 32) {
      const std::size_t left = cols - c0;
      const __m256i m0 = lanes(left), m1 = lanes(left > 8 ? left - 8 : 0), m2 = lanes(left > 16 ? left - 16 : 0),
                    m3 = lanes(left > 24 ? left - 24 : 0);
      __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
      for (std::int32_t j = offsets[s]; j < offsets[s + 1]; ++j) {
        const float* row = src + static_cast<std::size_t>(index != nullptr ? index[j] : j) * src_stride + c0;
        a0 = _mm256_add_ps(a0, _mm256_maskload_ps(row, m0));
        a1 = _mm256_add_ps(a1, _mm256_maskload_ps(row + 8, m1));
        a2 = _mm256_add_ps(a2, _mm256_maskload_ps(row + 16, m2));
        a3 = _mm256_add_ps(a3, _mm256_maskload_ps(row + 24, m3));
      }
      _mm256_maskstore_ps(o + c0, m0, a0);
      _mm256_maskstore_ps(o + c0 + 8, m1, a1);
      _mm256_maskstore_ps(o + c0 + 16, m2, a2);
      _mm256_maskstore_ps(o + c0 + 24, m3, a3);
    }
  }
}

}  // namespace pushgn::kernels
