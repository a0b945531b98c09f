// uint8 x int8 GEMM with int32 sums, 8 rows x 32 columns per tile, AVX-512 VNNI (vpdpbusd: four
// products of a uint8 and an int8 per int32 lane and step, so the packed weights interleave k
// quadruples per column). The epilogue is the scalar kernel's, vectorised (gemm.hpp).
// A call with mr < 8 rows runs a tile compiled for exactly mr rows (no work on absent rows).
#include <immintrin.h>

#include <cstring>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 8;
constexpr std::size_t kNr = 32;

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

// acc += the four uint8 x int8 products of each lane (vpdpbusd). Inline assembly ties the
// accumulator to its register: with _mm512_dpbusd_epi32 GCC 12 copied all 16 accumulators every
// k step and spilled two, which made this kernel no faster than the bf16 one.
inline void dpbusd(__m512i& acc, __m512i u8, __m512i s8) {
  asm("vpdpbusd %[s8], %[u8], %[acc]" : [acc] "+v"(acc) : [u8] "v"(u8), [s8] "v"(s8));
}

// A tile of MR rows (1..8): every row loop unrolled for exactly the rows there are.
template <std::size_t MR>
void tile(std::size_t nc, std::size_t kc, const std::uint8_t* a, std::size_t a_stride, const std::int8_t* w, void* c,
          std::size_t c_stride, const GemmEpilogue& ep, const QuantEpilogue& q) {
  const std::uint8_t* ar[MR];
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
    __m512i acc[MR][2];
#pragma GCC unroll 8
    for (std::size_t m = 0; m < MR; ++m) acc[m][0] = acc[m][1] = _mm512_setzero_si512();
    const std::int8_t* wp = w + (n0 / kNr) * kc * kNr;
    for (std::size_t k = 0; k < kc; k += 4) {
      const __m512i b0 = _mm512_loadu_si512(wp);
      const __m512i b1 = _mm512_loadu_si512(wp + 64);
      wp += 4 * kNr;
#pragma GCC unroll 8
      for (std::size_t m = 0; m < MR; ++m) {
        std::int32_t quad;
        std::memcpy(&quad, ar[m] + k, sizeof quad);
        const __m512i x = _mm512_set1_epi32(quad);
        dpbusd(acc[m][0], x, b0);
        dpbusd(acc[m][1], x, b1);
      }
    }
    const __m512i z0 = q.zero_sum != nullptr ? _mm512_loadu_si512(q.zero_sum + n0) : _mm512_setzero_si512();
    const __m512i z1 = q.zero_sum != nullptr ? _mm512_loadu_si512(q.zero_sum + n0 + 16) : _mm512_setzero_si512();
    const __m512 d0 = _mm512_loadu_ps(q.dequant + n0), d1 = _mm512_loadu_ps(q.dequant + n0 + 16);
    const __m512 s0 = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n0) : _mm512_set1_ps(1.0f);
    const __m512 s1 = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n0 + 16) : _mm512_set1_ps(1.0f);
    const __m512 t0 = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n0) : zero;
    const __m512 t1 = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n0 + 16) : zero;
    const __m512 inv = _mm512_set1_ps(q.out_inv_scale), out_zero = _mm512_set1_ps(static_cast<float>(q.out_zero));
    const __m512 top = _mm512_set1_ps(255.0f);
#pragma GCC unroll 8
    for (std::size_t m = 0; m < MR; ++m) {
      __m512 start0 = zero, start1 = zero;
      if (ep.init != nullptr) {
        start0 = _mm512_maskz_loadu_ps(m0, ir[m] + n0);
        start1 = _mm512_maskz_loadu_ps(m1, ir[m] + n0 + 16);
        if (ep.init2 != nullptr) {
          start0 = _mm512_add_ps(start0, _mm512_maskz_loadu_ps(m0, jr[m] + n0));
          start1 = _mm512_add_ps(start1, _mm512_maskz_loadu_ps(m1, jr[m] + n0 + 16));
        }
      }
      __m512 e0 = d0, e1 = d1;
      if (q.row_scale != nullptr) {
        const __m512 r = _mm512_set1_ps(q.row_scale[m]);
        e0 = _mm512_mul_ps(d0, r);
        e1 = _mm512_mul_ps(d1, r);
      }
      const __m512 x0 = _mm512_fmadd_ps(e0, _mm512_cvtepi32_ps(_mm512_add_epi32(acc[m][0], z0)), start0);
      const __m512 x1 = _mm512_fmadd_ps(e1, _mm512_cvtepi32_ps(_mm512_add_epi32(acc[m][1], z1)), start1);
      __m512 y0 = _mm512_fmadd_ps(x0, s0, t0);
      __m512 y1 = _mm512_fmadd_ps(x1, s1, t1);
      if (ep.relu) {  // max(y, 0) returns 0 for NaN, as the scalar kernel's !(y > 0)
        y0 = _mm512_max_ps(y0, zero);
        y1 = _mm512_max_ps(y1, zero);
      }
      if (q.store_u8) {
        std::uint8_t* out = static_cast<std::uint8_t*>(c) + cr[m] + n0;
        const auto to_u8 = [&](__m512 y) {
          __m512 r = _mm512_add_ps(_mm512_roundscale_ps(_mm512_mul_ps(y, inv), _MM_FROUND_TO_NEAREST_INT), out_zero);
          r = _mm512_min_ps(_mm512_max_ps(r, zero), top);  // NaN to 0, then at most 255
          return _mm512_cvtepi32_epi8(_mm512_cvtps_epi32(r));
        };
        _mm_mask_storeu_epi8(out, m0, to_u8(y0));
        _mm_mask_storeu_epi8(out + 16, m1, to_u8(y1));
      } else {
        float* out = static_cast<float*>(c) + cr[m] + n0;
        _mm512_mask_storeu_ps(out, m0, y0);
        _mm512_mask_storeu_ps(out + 16, m1, y1);
      }
    }
  }
}

}  // namespace

void u8s8_gemm_8x32__avx512vnni(std::size_t mr, std::size_t nc, std::size_t kc, const std::uint8_t* a,
                                std::size_t a_stride, const std::int8_t* w, void* c, std::size_t c_stride,
                                const GemmEpilogue& ep, const QuantEpilogue& q) {
  if (mr == 0) return;  // nothing to compute (as the scalar kernels)
  static constexpr decltype(&tile<1>) kTiles[kMr] = {tile<1>, tile<2>, tile<3>, tile<4>,
                                                     tile<5>, tile<6>, tile<7>, tile<8>};
  kTiles[(mr < kMr ? mr : kMr) - 1](nc, kc, a, a_stride, w, c, c_stride, ep, q);
}

}  // namespace pushgn::kernels
