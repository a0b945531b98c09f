// fp32 C (+)= A^T B, 8 x 32 tile (16 zmm accumulators), AVX-512F: both operands k-major and
// unpacked (the weight gradient dW = dY^T X of training reads dY and X as they are).
// Columns m >= mr alias the last valid column: they repeat its work and store nothing.
#include <immintrin.h>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 8;

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

}  // namespace

void f32_gemm_tn_8x32__avx512f(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                               const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate) {
  std::size_t col[kMr];
  for (std::size_t m = 0; m < kMr; ++m) col[m] = m < mr ? m : mr - 1;
  const __mmask16 m0 = lanes(nc), m1 = lanes(nc > 16 ? nc - 16 : 0);
  __m512 acc[kMr][2];
#pragma GCC unroll 8
  for (std::size_t m = 0; m < kMr; ++m) acc[m][0] = acc[m][1] = _mm512_setzero_ps();
  for (std::size_t k = 0; k < kc; ++k) {
    const float* ak = a + k * a_stride;
    const float* bk = b + k * b_stride;
    const __m512 b0 = _mm512_maskz_loadu_ps(m0, bk);
    const __m512 b1 = _mm512_maskz_loadu_ps(m1, bk + 16);
#pragma GCC unroll 8
    for (std::size_t m = 0; m < kMr; ++m) {
      const __m512 x = _mm512_set1_ps(ak[col[m]]);
      acc[m][0] = _mm512_fmadd_ps(x, b0, acc[m][0]);
      acc[m][1] = _mm512_fmadd_ps(x, b1, acc[m][1]);
    }
  }
  // Unrolled with a test rather than a loop to mr: indexing acc by a run-time bound would make
  // the compiler keep the accumulators in memory.
#pragma GCC unroll 8
  for (std::size_t m = 0; m < kMr; ++m) {
    if (m >= mr) break;
    float* cm = c + m * c_stride;
    __m512 y0 = acc[m][0], y1 = acc[m][1];
    if (accumulate) {
      y0 = _mm512_add_ps(_mm512_maskz_loadu_ps(m0, cm), y0);
      y1 = _mm512_add_ps(_mm512_maskz_loadu_ps(m1, cm + 16), y1);
    }
    _mm512_mask_storeu_ps(cm, m0, y0);
    _mm512_mask_storeu_ps(cm + 16, m1, y1);
  }
}

}  // namespace pushgn::kernels
