// bf16 GEMM with fp32 accumulation, 8 rows x 32 columns per tile, AVX-512 BF16 (vdpbf16ps:
// each step consumes a pair of k, so the packed weights interleave k pairs per column).
// A call with mr < 8 rows runs a tile compiled for exactly mr rows (no work on absent rows).
#include <immintrin.h>

#include <cstring>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 8;
constexpr std::size_t kNr = 32;

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

// Reinterpretations between the integer and bf16 vector types (memcpy: no aliasing questions).
__m512bh as_bh(__m512i x) {
  __m512bh y;
  std::memcpy(&y, &x, sizeof y);
  return y;
}
__m256i as_bits(__m256bh x) {
  __m256i y;
  std::memcpy(&y, &x, sizeof y);
  return y;
}

// A tile of MR rows (1..8): every row loop unrolled for exactly the rows there are.
template <std::size_t MR>
void tile(std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride, const bf16* w, void* c,
          std::size_t c_stride, const GemmEpilogue& ep) {
  const bf16* ar[MR];
  const float* ir[MR];
  const float* jr[MR];
  std::size_t cr[MR];  // element offset of each output row
  for (std::size_t m = 0; m < MR; ++m) {
    ar[m] = a + m * a_stride;
    cr[m] = m * c_stride;
    ir[m] = ep.init != nullptr ? ep.init + (ep.init_index != nullptr ? ep.init_index[m] : m) * ep.init_stride : nullptr;
    jr[m] = ep.init2 != nullptr ? ep.init2 + (ep.init2_index != nullptr ? ep.init2_index[m] : m) * ep.init2_stride
                                : nullptr;
  }
  const __m512 zero = _mm512_setzero_ps();
  for (std::size_t n0 = 0; n0 < nc; n0 += kNr) {
    const std::size_t left = nc - n0;
    const __mmask16 m0 = lanes(left), m1 = lanes(left > 16 ? left - 16 : 0);
    __m512 acc[MR][2];
    if (ep.init != nullptr) {
#pragma GCC unroll 8
      for (std::size_t m = 0; m < MR; ++m) {
        acc[m][0] = _mm512_maskz_loadu_ps(m0, ir[m] + n0);
        acc[m][1] = _mm512_maskz_loadu_ps(m1, ir[m] + n0 + 16);
      }
      if (ep.init2 != nullptr) {
#pragma GCC unroll 8
        for (std::size_t m = 0; m < MR; ++m) {
          acc[m][0] = _mm512_add_ps(acc[m][0], _mm512_maskz_loadu_ps(m0, jr[m] + n0));
          acc[m][1] = _mm512_add_ps(acc[m][1], _mm512_maskz_loadu_ps(m1, jr[m] + n0 + 16));
        }
      }
    } else {
#pragma GCC unroll 8
      for (std::size_t m = 0; m < MR; ++m) acc[m][0] = acc[m][1] = zero;
    }
    const bf16* wp = w + (n0 / kNr) * kc * kNr;
    for (std::size_t k = 0; k < kc; k += 2) {
      const __m512bh b0 = as_bh(_mm512_loadu_si512(wp));
      const __m512bh b1 = as_bh(_mm512_loadu_si512(wp + 32));
      wp += 2 * kNr;
#pragma GCC unroll 8
      for (std::size_t m = 0; m < MR; ++m) {
        std::int32_t pair;
        std::memcpy(&pair, ar[m] + k, sizeof pair);
        const __m512bh x = as_bh(_mm512_set1_epi32(pair));
        acc[m][0] = _mm512_dpbf16_ps(acc[m][0], x, b0);
        acc[m][1] = _mm512_dpbf16_ps(acc[m][1], x, b1);
      }
    }
    const __m512 s0 = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n0) : _mm512_set1_ps(1.0f);
    const __m512 s1 = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n0 + 16) : _mm512_set1_ps(1.0f);
    const __m512 t0 = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n0) : zero;
    const __m512 t1 = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n0 + 16) : zero;
#pragma GCC unroll 8
    for (std::size_t m = 0; m < MR; ++m) {
      __m512 y0 = _mm512_fmadd_ps(acc[m][0], s0, t0);
      __m512 y1 = _mm512_fmadd_ps(acc[m][1], s1, t1);
      if (ep.relu) {
        y0 = _mm512_max_ps(y0, zero);
        y1 = _mm512_max_ps(y1, zero);
      }
      if (ep.store_bf16) {
        bf16* out = static_cast<bf16*>(c) + cr[m] + n0;
        _mm256_mask_storeu_epi16(out, m0, as_bits(_mm512_cvtneps_pbh(y0)));
        _mm256_mask_storeu_epi16(out + 16, m1, as_bits(_mm512_cvtneps_pbh(y1)));
      } else {
        float* out = static_cast<float*>(c) + cr[m] + n0;
        _mm512_mask_storeu_ps(out, m0, y0);
        _mm512_mask_storeu_ps(out + 16, m1, y1);
      }
    }
  }
}

}  // namespace

void bf16_gemm_8x32__avx512bf16(std::size_t mr, std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride,
                                const bf16* w, void* c, std::size_t c_stride, const GemmEpilogue& ep) {
  if (mr == 0) return;  // nothing to compute (as the scalar kernels)
  static constexpr decltype(&tile<1>) kTiles[kMr] = {tile<1>, tile<2>, tile<3>, tile<4>,
                                                     tile<5>, tile<6>, tile<7>, tile<8>};
  kTiles[(mr < kMr ? mr : kMr) - 1](nc, kc, a, a_stride, w, c, c_stride, ep);
}

}  // namespace pushgn::kernels
