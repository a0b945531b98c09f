// Segmented / gathered row sums, AVX-512F: 64 columns per pass held in registers while the
// segment's rows stream by.
#include <immintrin.h>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

}  // namespace

void f32_segsum__avx512f(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                         const std::int32_t* offsets, const std::int32_t* index, float* out, std::size_t out_stride) {
  for (std::size_t s = 0; s < segments; ++s) {
    float* o = out + s * out_stride;
    for (std::size_t c0 = 0; c0 < cols; c0 += 64) {
      const std::size_t left = cols - c0;
      const __mmask16 m0 = lanes(left), m1 = lanes(left > 16 ? left - 16 : 0), m2 = lanes(left > 32 ? left - 32 : 0),
                      m3 = lanes(left > 48 ? left - 48 : 0);
      __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
      for (std::int32_t j = offsets[s]; j < offsets[s + 1]; ++j) {
        const float* row = src + static_cast<std::size_t>(index != nullptr ? index[j] : j) * src_stride + c0;
        a0 = _mm512_add_ps(a0, _mm512_maskz_loadu_ps(m0, row));
        a1 = _mm512_add_ps(a1, _mm512_maskz_loadu_ps(m1, row + 16));
        a2 = _mm512_add_ps(a2, _mm512_maskz_loadu_ps(m2, row + 32));
        a3 = _mm512_add_ps(a3, _mm512_maskz_loadu_ps(m3, row + 48));
      }
      _mm512_mask_storeu_ps(o + c0, m0, a0);
      _mm512_mask_storeu_ps(o + c0 + 16, m1, a1);
      _mm512_mask_storeu_ps(o + c0 + 32, m2, a2);
      _mm512_mask_storeu_ps(o + c0 + 48, m3, a3);
    }
  }
}

}  // namespace pushgn::kernels
