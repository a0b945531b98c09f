// fp32 GEMM, 6 rows x 16 columns per tile (12 ymm accumulators), AVX2 + FMA.
// Rows beyond mr alias the last valid row: they repeat its work and store the same values.
#include <immintrin.h>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 6;
constexpr std::size_t kNr = 16;

// Lane mask (all bits set in lanes < n) for maskload/maskstore.
__m256i lanes(std::size_t n) {
  const int count = n >= 8 ? 8 : static_cast<int>(n);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

}  // namespace

void f32_gemm_6x16__avx2_fma(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                             const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep) {
  const float* ar[kMr];
  const float* ir[kMr];
  const float* jr[kMr];
  float* cr[kMr];
  for (std::size_t m = 0; m < kMr; ++m) {
    const std::size_t row = m < mr ? m : mr - 1;
    ar[m] = a + row * a_stride;
    cr[m] = c + row * c_stride;
    ir[m] =
        ep.init != nullptr ? ep.init + (ep.init_index != nullptr ? ep.init_index[row] : row) * ep.init_stride : nullptr;
    jr[m] = ep.init2 != nullptr ? ep.init2 + (ep.init2_index != nullptr ? ep.init2_index[row] : row) * ep.init2_stride
                                : nullptr;
  }
  const __m256 zero = _mm256_setzero_ps();
  for (std::size_t n0 = 0; n0 < nc; n0 += kNr) {
    const std::size_t left = nc - n0;
    const __m256i m0 = lanes(left), m1 = lanes(left > 8 ? left - 8 : 0);
    __m256 acc[kMr][2];
    if (ep.init != nullptr) {
#pragma GCC unroll 6
      for (std::size_t m = 0; m < kMr; ++m) {
        acc[m][0] = _mm256_maskload_ps(ir[m] + n0, m0);
        acc[m][1] = _mm256_maskload_ps(ir[m] + n0 + 8, m1);
      }
      if (ep.init2 != nullptr) {
#pragma GCC unroll 6
        for (std::size_t m = 0; m < kMr; ++m) {
          acc[m][0] = _mm256_add_ps(acc[m][0], _mm256_maskload_ps(jr[m] + n0, m0));
          acc[m][1] = _mm256_add_ps(acc[m][1], _mm256_maskload_ps(jr[m] + n0 + 8, m1));
        }
      }
    } else {
#pragma GCC unroll 6
      for (std::size_t m = 0; m < kMr; ++m) acc[m][0] = acc[m][1] = zero;
    }
    const float* wp = w + (n0 / kNr) * kc * kNr;
    for (std::size_t k = 0; k < kc; ++k) {
      const __m256 b0 = _mm256_loadu_ps(wp);
      const __m256 b1 = _mm256_loadu_ps(wp + 8);
      wp += kNr;
#pragma GCC unroll 6
      for (std::size_t m = 0; m < kMr; ++m) {
        const __m256 x = _mm256_broadcast_ss(ar[m] + k);
        acc[m][0] = _mm256_fmadd_ps(x, b0, acc[m][0]);
        acc[m][1] = _mm256_fmadd_ps(x, b1, acc[m][1]);
      }
    }
    const __m256 s0 = ep.scale != nullptr ? _mm256_loadu_ps(ep.scale + n0) : _mm256_set1_ps(1.0f);
    const __m256 s1 = ep.scale != nullptr ? _mm256_loadu_ps(ep.scale + n0 + 8) : _mm256_set1_ps(1.0f);
    const __m256 t0 = ep.shift != nullptr ? _mm256_loadu_ps(ep.shift + n0) : zero;
    const __m256 t1 = ep.shift != nullptr ? _mm256_loadu_ps(ep.shift + n0 + 8) : zero;
#pragma GCC unroll 6
    for (std::size_t m = 0; m < kMr; ++m) {
      __m256 y0 = _mm256_fmadd_ps(acc[m][0], s0, t0);
      __m256 y1 = _mm256_fmadd_ps(acc[m][1], s1, t1);
      if (ep.relu) {
        y0 = _mm256_max_ps(y0, zero);
        y1 = _mm256_max_ps(y1, zero);
      }
      _mm256_maskstore_ps(cr[m] + n0, m0, y0);
      _mm256_maskstore_ps(cr[m] + n0 + 8, m1, y1);
    }
  }
}

}  // namespace pushgn::kernels
