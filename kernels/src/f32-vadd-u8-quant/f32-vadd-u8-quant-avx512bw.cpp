// Row-wise y += x with the sums quantised per row (rows.hpp), AVX-512 (BW and VL): the scalar
// kernel's results, bit for bit. Each row's maximum is taken from the sums while they are still in
// registers, so the quantisation reads each row once more, from L1, where a separate add and
// quantisation would read it twice more from wherever the latents live.
#include <immintrin.h>

#include <cstring>

#include "f32-u8-quant/u8-quant-avx512bw.hpp"
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

// y[c] += x[c] over one row; returns the partial maxima of |y| (NaN skipped, as largest() does:
// the running maximum is max_ps's second operand), in two chains.
__m512 add_row(const float* x, float* y, std::size_t cols) {
  __m512 m[2] = {_mm512_setzero_ps(), _mm512_setzero_ps()};
  std::size_t c = 0, chain = 0;
  for (; c + 16 <= cols; c += 16, chain ^= 1) {
    const __m512 s = _mm512_add_ps(_mm512_loadu_ps(y + c), _mm512_loadu_ps(x + c));
    _mm512_storeu_ps(y + c, s);
    m[chain] = _mm512_max_ps(_mm512_abs_ps(s), m[chain]);
  }
  if (c < cols) {
    const __mmask16 k = lanes(cols - c);
    const __m512 s = _mm512_add_ps(_mm512_maskz_loadu_ps(k, y + c), _mm512_maskz_loadu_ps(k, x + c));
    _mm512_mask_storeu_ps(y + c, k, s);
    m[chain] = _mm512_max_ps(_mm512_abs_ps(s), m[chain]);
  }
  return _mm512_max_ps(m[0], m[1]);
}

}  // namespace

void f32_vadd_u8_quant__avx512bw(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                                 std::size_t x_stride, float* y, std::size_t y_stride, std::uint8_t* q,
                                 std::size_t q_stride, float* row_scale) {
  for (std::size_t i0 = 0; i0 < rows; i0 += kBlock) {
    const std::size_t count = rows - i0 < kBlock ? rows - i0 : kBlock;
    alignas(32) float inv[kBlock];
    __m512 partial[kBlock];
    for (std::size_t i = 0; i < kBlock; ++i) {
      partial[i] = i >= count ? _mm512_setzero_ps() : add_row(x + (i0 + i) * x_stride, y + (i0 + i) * y_stride, cols);
    }
    block_scales(partial, count, false, row_scale + i0, inv);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint8_t* out = q + (i0 + i) * q_stride;
      quantise_row<false>(y + (i0 + i) * y_stride, cols, _mm512_set1_ps(inv[i]), out);
      if (padded_cols > cols) std::memset(out + cols, 128, padded_cols - cols);
    }
  }
}

}  // namespace pushgn::kernels
