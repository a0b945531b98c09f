// Rows to uint8 with a scale per row (rows.hpp), AVX-512 (BW and VL for the byte stores): the
// scalar kernel's operations, 16 columns at a time.
#include <immintrin.h>

#include <cstring>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

}  // namespace

void f32_u8_quant__avx512bw(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                            std::size_t x_stride, bool nonnegative, std::uint8_t* q, std::size_t q_stride,
                            float* row_scale) {
  const float levels = nonnegative ? 255.0f : 127.0f, zero = nonnegative ? 0.0f : 128.0f;
  const __m512 zero_point = _mm512_set1_ps(zero), low = _mm512_setzero_ps(), top = _mm512_set1_ps(255.0f);
  for (std::size_t i = 0; i < rows; ++i) {
    const float* in = x + i * x_stride;
    std::uint8_t* out = q + i * q_stride;
    __m512 largest = _mm512_setzero_ps();
    for (std::size_t c = 0; c < cols; c += 16) {
      const __m512 v = _mm512_maskz_loadu_ps(lanes(cols - c), in + c);  // masked lanes read 0
      largest = _mm512_max_ps(largest, nonnegative ? v : _mm512_abs_ps(v));
    }
    const float m = _mm512_reduce_max_ps(largest);
    const float scale = m > 0.0f ? m / levels : 1.0f, inv_scalar = 1.0f / scale;
    row_scale[i] = scale;
    const __m512 inv = _mm512_set1_ps(inv_scalar);
    for (std::size_t c = 0; c < cols; c += 16) {
      const __mmask16 k = lanes(cols - c);
      const __m512 v = _mm512_maskz_loadu_ps(k, in + c);
      __m512 r = _mm512_add_ps(_mm512_roundscale_ps(_mm512_mul_ps(v, inv), _MM_FROUND_TO_NEAREST_INT), zero_point);
      r = _mm512_min_ps(_mm512_max_ps(r, low), top);
      _mm_mask_storeu_epi8(out + c, k, _mm512_cvtepi32_epi8(_mm512_cvtps_epi32(r)));
    }
    if (padded_cols > cols) std::memset(out + cols, static_cast<int>(zero), padded_cols - cols);
  }
}

}  // namespace pushgn::kernels
