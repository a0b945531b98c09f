// bf16 GEMM with fp32 accumulation for a single row, up to 128 columns (4 panels of the 8x32
// kernel's packing, 8 zmm accumulators) per pass, AVX-512 BF16. The same per-column arithmetic in
// the same order as the 8x32 kernel, so the results equal its results bit for bit.
#include <immintrin.h>

#include <cstring>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kNr = 32;  // packing panel (the 8x32 kernel's)

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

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

// Columns [n0, n0 + 32 * P) (P panels; lanes past nc masked off).
template <std::size_t P>
void pass(std::size_t n0, std::size_t nc, std::size_t kc, const bf16* a, const bf16* w, void* c, const float* init,
          const float* init2, const GemmEpilogue& ep) {
  constexpr std::size_t kV = 2 * P;
  __mmask16 mask[kV];
  for (std::size_t v = 0; v < kV; ++v) {
    const std::size_t first = n0 + 16 * v;
    mask[v] = lanes(first < nc ? nc - first : 0);
  }
  __m512 acc[kV];
  for (std::size_t v = 0; v < kV; ++v) {
    acc[v] = init != nullptr ? _mm512_maskz_loadu_ps(mask[v], init + n0 + 16 * v) : _mm512_setzero_ps();
    if (init2 != nullptr) acc[v] = _mm512_add_ps(acc[v], _mm512_maskz_loadu_ps(mask[v], init2 + n0 + 16 * v));
  }
  const bf16* wp = w + (n0 / kNr) * kc * kNr;
  for (std::size_t k = 0; k < kc; k += 2) {
    std::int32_t pair;
    std::memcpy(&pair, a + k, sizeof pair);
    const __m512bh x = as_bh(_mm512_set1_epi32(pair));
    for (std::size_t v = 0; v < kV; ++v) {
      const bf16* b = wp + (v / 2) * kc * kNr + k * kNr + (v % 2) * 32;
      acc[v] = _mm512_dpbf16_ps(acc[v], x, as_bh(_mm512_loadu_si512(b)));
    }
  }
  const __m512 zero = _mm512_setzero_ps();
  for (std::size_t v = 0; v < kV; ++v) {
    const std::size_t n = n0 + 16 * v;
    const __m512 s = ep.scale != nullptr ? _mm512_loadu_ps(ep.scale + n) : _mm512_set1_ps(1.0f);
    const __m512 t = ep.shift != nullptr ? _mm512_loadu_ps(ep.shift + n) : zero;
    __m512 y = _mm512_fmadd_ps(acc[v], s, t);
    if (ep.relu) y = _mm512_max_ps(y, zero);
    if (ep.store_bf16) {
      _mm256_mask_storeu_epi16(static_cast<bf16*>(c) + n, mask[v], as_bits(_mm512_cvtneps_pbh(y)));
    } else {
      _mm512_mask_storeu_ps(static_cast<float*>(c) + n, mask[v], y);
    }
  }
}

}  // namespace

void bf16_gemm_1x128__avx512bf16(std::size_t /*mr = 1*/, std::size_t nc, std::size_t kc, const bf16* a,
                                 std::size_t /*a_stride*/, const bf16* w, void* c, std::size_t /*c_stride*/,
                                 const GemmEpilogue& ep) {
  const float* init =
      ep.init != nullptr ? ep.init + (ep.init_index != nullptr ? ep.init_index[0] : 0) * ep.init_stride : nullptr;
  const float* init2 = init != nullptr && ep.init2 != nullptr
                           ? ep.init2 + (ep.init2_index != nullptr ? ep.init2_index[0] : 0) * ep.init2_stride
                           : nullptr;
  for (std::size_t n0 = 0; n0 < nc; n0 += 4 * kNr) {
    switch ((nc - n0 + kNr - 1) / kNr) {
      case 1:
        pass<1>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
      case 2:
        pass<2>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
      case 3:
        pass<3>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
      default:
        pass<4>(n0, nc, kc, a, w, c, init, init2, ep);
        break;
    }
  }
}

}  // namespace pushgn::kernels
