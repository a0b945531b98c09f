// fp32 C (+)= A^T B, 6 x 16 tile (12 ymm accumulators), AVX2 + FMA: both operands k-major and
// unpacked. Columns m >= mr alias the last valid column; tails of nc load and store by mask.
#include <immintrin.h>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 6;

// Lane mask of the first n (<= 8) of 8 floats.
__m256i lanes(std::size_t n) {
  const __m256i index = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(n)), index);
}

}  // namespace

void f32_gemm_tn_6x16__avx2_fma(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                                const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate) {
  std::size_t col[kMr];
  for (std::size_t m = 0; m < kMr; ++m) col[m] = m < mr ? m : mr - 1;
  const __m256i m0 = lanes(nc >= 8 ? 8 : nc), m1 = lanes(nc > 8 ? nc - 8 : 0);
  __m256 acc[kMr][2];
#pragma GCC unroll 6
  for (std::size_t m = 0; m < kMr; ++m) acc[m][0] = acc[m][1] = _mm256_setzero_ps();
  for (std::size_t k = 0; k < kc; ++k) {
    const float* ak = a + k * a_stride;
    const float* bk = b + k * b_stride;
    const __m256 b0 = _mm256_maskload_ps(bk, m0);
    const __m256 b1 = _mm256_maskload_ps(bk + 8, m1);
#pragma GCC unroll 6
    for (std::size_t m = 0; m < kMr; ++m) {
      const __m256 x = _mm256_broadcast_ss(ak + col[m]);
      acc[m][0] = _mm256_fmadd_ps(x, b0, acc[m][0]);
      acc[m][1] = _mm256_fmadd_ps(x, b1, acc[m][1]);
    }
  }
  // Unrolled with a test rather than a loop to mr: indexing acc by a run-time bound would make
  // the compiler keep the accumulators in memory.
#pragma GCC unroll 6
  for (std::size_t m = 0; m < kMr; ++m) {
    if (m >= mr) break;
    float* cm = c + m * c_stride;
    __m256 y0 = acc[m][0], y1 = acc[m][1];
    if (accumulate) {
      y0 = _mm256_add_ps(_mm256_maskload_ps(cm, m0), y0);
      y1 = _mm256_add_ps(_mm256_maskload_ps(cm + 8, m1), y1);
    }
    _mm256_maskstore_ps(cm, m0, y0);
    _mm256_maskstore_ps(cm + 8, m1, y1);
  }
}

}  // namespace pushgn::kernels
