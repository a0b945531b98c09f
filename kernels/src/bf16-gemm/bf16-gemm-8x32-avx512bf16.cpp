// bf16 GEMM with fp32 accumulation, 8 rows x 32 columns per tile (up to 6 rows x 64 columns),
// AVX-512 BF16 (vdpbf16ps: each step consumes a pair of k, so the packed weights interleave k
// pairs per column). A call with mr < 8 rows runs a tile compiled for exactly mr rows (no work on
// absent rows).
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

// MR rows (1..8) by NV x 16 columns (NV = 2: one packed panel of 32; NV = 4: two adjacent panels),
// every loop unrolled. Each output column is the same chain of vdpbf16ps over k whatever MR and
// NV are, so every tile gives the same bits per row.
template <std::size_t MR, std::size_t NV>
void columns(std::size_t n0, std::size_t nc, std::size_t kc, const bf16* const* ar, const float* const* ir,
             const float* const* jr, const std::size_t* cr, const bf16* w, void* c, const GemmEpilogue& ep) {
  const std::size_t left = nc - n0;
  __mmask16 mask[NV];
#pragma GCC unroll 4
  for (std::size_t v = 0; v < NV; ++v) mask[v] = lanes(left > 16 * v ? left - 16 * v : 0);
  const __m512 zero = _mm512_setzero_ps();
  __m512 acc[MR][NV];
  if (ep.init != nullptr) {
#pragma GCC unroll 8
    for (std::size_t m = 0; m < MR; ++m) {
#pragma GCC unroll 4
      for (std::size_t v = 0; v < NV; ++v) acc[m][v] = _mm512_maskz_loadu_ps(mask[v], ir[m] + n0 + 16 * v);
    }
    if (ep.init2 != nullptr) {
#pragma GCC unroll 8
      for (std::size_t m = 0; m < MR; ++m) {
#pragma GCC unroll 4
        for (std::size_t v = 0; v < NV; ++v)
          acc[m][v] = _mm512_add_ps(acc[m][v], _mm512_maskz_loadu_ps(mask[v], jr[m] + n0 + 16 * v));
      }
    }
  } else {
#pragma GCC unroll 8
    for (std::size_t m = 0; m < MR; ++m) {
#pragma GCC unroll 4
      for (std::size_t v = 0; v < NV; ++v) acc[m][v] = zero;
    }
  }
  // Panel p holds columns [32p, 32p + 32), k pairs interleaved: vector v of a k pair is in panel
  // n0 / 32 + v / 2, at (v % 2) * 32 elements.
  const bf16* wp = w + (n0 / kNr) * kc * kNr;
  const std::size_t panel = kc * kNr;
  for (std::size_t k = 0; k < kc; k += 2) {
    __m512bh b[NV];
#pragma GCC unroll 4
    for (std::size_t v = 0; v < NV; ++v) b[v] = as_bh(_mm512_loadu_si512(wp + (v / 2) * panel + (v % 2) * 32));
    wp += 2 * kNr;
#pragma GCC unroll 8
    for (std::size_t m = 0; m < MR; ++m) {
      std::int32_t pair;
      std::memcpy(&pair, ar[m] + k, sizeof pair);
      const __m512bh x = as_bh(_mm512_set1_epi32(pair));
#pragma GCC unroll 4
      for (std::size_t v = 0; v < NV; ++v) acc[m][v] = _mm512_dpbf16_ps(acc[m][v], x, b[v]);
    }
  }
  __m512 scale[NV], shift[NV];
#pragma GCC unroll 4
  for (std::size_t v = 0; v < NV; ++v) {
    scale[v] = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n0 + 16 * v) : _mm512_set1_ps(1.0f);
    shift[v] = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n0 + 16 * v) : zero;
  }
#pragma GCC unroll 8
  for (std::size_t m = 0; m < MR; ++m) {
#pragma GCC unroll 4
    for (std::size_t v = 0; v < NV; ++v) {
      __m512 y = _mm512_fmadd_ps(acc[m][v], scale[v], shift[v]);
      if (ep.relu) y = _mm512_max_ps(y, zero);
      if (ep.store_bf16) {
        _mm256_mask_storeu_epi16(static_cast<bf16*>(c) + cr[m] + n0 + 16 * v, mask[v], as_bits(_mm512_cvtneps_pbh(y)));
      } else {
        _mm512_mask_storeu_ps(static_cast<float*>(c) + cr[m] + n0 + 16 * v, mask[v], y);
      }
    }
  }
}

// A tile of MR rows (1..8). Up to 6 rows, two panels at a time where there are two: 2 x 16 lanes
// per row give too few independent accumulators to hide vdpbf16ps's latency. Measured on one
// 5-object scene, one push, one thread (its node MLPs are 5-row tiles): 0.089 -> 0.078 ms a
// prediction. The same in the fp32 kernel changed nothing there (FMA's latency is shorter).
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
  std::size_t n0 = 0;
  if constexpr (MR <= 6) {
    for (; n0 + kNr < nc; n0 += 2 * kNr) columns<MR, 4>(n0, nc, kc, ar, ir, jr, cr, w, c, ep);
  }
  for (; n0 < nc; n0 += kNr) columns<MR, 2>(n0, nc, kc, ar, ir, jr, cr, w, c, ep);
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
