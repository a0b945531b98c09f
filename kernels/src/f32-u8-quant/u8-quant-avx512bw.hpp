// Row quantisation pieces shared by the AVX-512 kernels that write quantised rows
// (f32-u8-quant, f32-vadd-u8-quant): rows in blocks of 8, the block's maxima reduced by one shuffle
// tree, its scales by one vector division, then the bytes, 64 columns per store. Include only
// from files compiled with AVX-512 F, BW and VL; every includer gets its own copy (internal
// linkage), so kernels built for other ISAs never share these definitions.
#pragma once

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace pushgn::kernels {
namespace {

constexpr std::size_t kBlock = 8;

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

// The partial maxima of x[c] (nonnegative) or |x[c]| over a row, one per lane, NaN skipped
// (max_ps returns its second operand when either is NaN, and the running maximum never is NaN);
// whole vectors in two chains, then one masked tail. Every lane is +0 or more.
template <bool kNonnegative>
__m512 largest(const float* x, std::size_t cols) {
  const auto magnitude = [](__m512 v) { return kNonnegative ? v : _mm512_abs_ps(v); };
  __m512 m0 = _mm512_setzero_ps(), m1 = _mm512_setzero_ps();
  std::size_t c = 0;
  for (; c + 32 <= cols; c += 32) {
    m0 = _mm512_max_ps(magnitude(_mm512_loadu_ps(x + c)), m0);
    m1 = _mm512_max_ps(magnitude(_mm512_loadu_ps(x + c + 16)), m1);
  }
  if (c + 16 <= cols) {
    m0 = _mm512_max_ps(magnitude(_mm512_loadu_ps(x + c)), m0);
    c += 16;
  }
  if (c < cols) m1 = _mm512_max_ps(magnitude(_mm512_maskz_loadu_ps(lanes(cols - c), x + c)), m1);
  return _mm512_max_ps(m0, m1);
}

// Lane i of the result: the largest element of v[i], for 8 vectors at once (a tree of shuffles
// shared by the rows: 27 operations against 8 separate reductions' ~70). The elements are +0 or
// more and never NaN, so the order of the maxima does not change the result.
__m256 block_maxima(const __m512 v[kBlock]) {
  // [max of a's 256-bit halves | max of b's]: rows a and b, 8 partial maxima each.
  const auto halves = [](__m512 a, __m512 b) {
    return _mm512_max_ps(_mm512_shuffle_f32x4(a, b, 0x44), _mm512_shuffle_f32x4(a, b, 0xEE));
  };
  // From [a0 a1 b0 b1] and [c0 c1 d0 d1] (128-bit lanes): [max(a0, a1), max(b0, b1), ...].
  const auto quarters = [](__m512 ab, __m512 cd) {
    return _mm512_max_ps(_mm512_shuffle_f32x4(ab, cd, 0x88), _mm512_shuffle_f32x4(ab, cd, 0xDD));
  };
  // Every element of a 128-bit lane becomes the lane's largest.
  const auto within = [](__m512 q) {
    q = _mm512_max_ps(q, _mm512_permute_ps(q, 0xB1));     // swap neighbours
    return _mm512_max_ps(q, _mm512_permute_ps(q, 0x4E));  // swap the pairs
  };
  const __m512 low = within(quarters(halves(v[0], v[1]), halves(v[2], v[3])));
  const __m512 high = within(quarters(halves(v[4], v[5]), halves(v[6], v[7])));
  const __m512i first = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 0, 0, 0, 0, 0, 0, 0, 0);
  return _mm512_castps512_ps256(_mm512_permutex2var_ps(low, first, high));
}

// One row's bytes: q = clamp(round(x * inv) + zero, 0, 255) as integers. Only the top needs a
// clamp in fp32 (min(top, r) keeps NaN, which converts to INT_MIN): every other value converts to
// a 32-bit integer exactly, and the saturating packs (or, for the tail, a max with 0 and an
// unsigned saturating store) clamp the rest; a NaN or -inf product comes out 0 and a +inf one
// (a scale that underflowed to 0) 255, as in the scalar kernel.
template <bool kNonnegative>
void quantise_row(const float* in, std::size_t cols, __m512 inv, std::uint8_t* out) {
  const __m512 top = _mm512_set1_ps(kNonnegative ? 255.0f : 127.0f);
  const __m512i zero_point = _mm512_set1_epi32(kNonnegative ? 0 : 128);
  const auto level = [&](__m512 v) {
    const __m512i r = _mm512_cvt_roundps_epi32(_mm512_min_ps(top, _mm512_mul_ps(v, inv)),
                                               _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    return kNonnegative ? r : _mm512_add_epi32(r, zero_point);
  };
  // After two saturating packs each dword holds 4 bytes of one source, the sources interleaved by
  // 128-bit lane; one permutation restores column order.
  const __m512i order = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  std::size_t c = 0;
  for (; c + 64 <= cols; c += 64) {
    const __m512i ab = _mm512_packus_epi32(level(_mm512_loadu_ps(in + c)), level(_mm512_loadu_ps(in + c + 16)));
    const __m512i cd = _mm512_packus_epi32(level(_mm512_loadu_ps(in + c + 32)), level(_mm512_loadu_ps(in + c + 48)));
    _mm512_storeu_si512(out + c, _mm512_permutexvar_epi32(order, _mm512_packus_epi16(ab, cd)));
  }
  for (; c < cols; c += 16) {
    const __mmask16 k = lanes(cols - c);
    const __m512i r = _mm512_max_epi32(level(_mm512_maskz_loadu_ps(k, in + c)), _mm512_setzero_si512());
    _mm_mask_storeu_epi8(out + c, k, _mm512_cvtusepi32_epi8(r));
  }
}

// scale = m / levels, or 1 for a row of zeros (m = 0); inv = 1 / scale: IEEE divisions, as the
// scalar kernel's. Writes the first `count` scales to row_scale and all 8 inverses to inv.
inline void block_scales(const __m512 partial[kBlock], std::size_t count, bool nonnegative, float* row_scale,
                         float inv[kBlock]) {
  const float levels = nonnegative ? 255.0f : 127.0f;
  const __m256 mv = block_maxima(partial);
  const __m256 scale = _mm256_blendv_ps(_mm256_set1_ps(1.0f), _mm256_div_ps(mv, _mm256_set1_ps(levels)),
                                        _mm256_cmp_ps(mv, _mm256_setzero_ps(), _CMP_GT_OQ));
  _mm256_storeu_ps(inv, _mm256_div_ps(_mm256_set1_ps(1.0f), scale));
  _mm256_mask_storeu_ps(row_scale, static_cast<__mmask8>((1u << count) - 1u), scale);
}

}  // namespace
}  // namespace pushgn::kernels
