// Rows to uint8 with a scale per row (rows.hpp), AVX-512 (BW and VL for the byte and scale stores): the
// scalar kernel's results, bit for bit. Rows go in blocks of 8: the maxima of a block first (their
// reductions as one tree), its scales by one vector division (a scalar division per row, and the
// reduction before it, are a long dependency chain next to a row of 64-256 columns), then the
// bytes, 64 columns per store.
#include <immintrin.h>

#include <cstring>

#include "f32-u8-quant/u8-quant-avx512bw.hpp"
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

void f32_u8_quant__avx512bw(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                            std::size_t x_stride, bool nonnegative, std::uint8_t* q, std::size_t q_stride,
                            float* row_scale) {
  const int zero = nonnegative ? 0 : 128;
  for (std::size_t i0 = 0; i0 < rows; i0 += kBlock) {
    const std::size_t count = rows - i0 < kBlock ? rows - i0 : kBlock;
    alignas(32) float inv[kBlock];
    __m512 partial[kBlock];
    for (std::size_t i = 0; i < kBlock; ++i) {
      const float* row = x + (i0 + i) * x_stride;
      partial[i] =
          i >= count ? _mm512_setzero_ps() : (nonnegative ? largest<true>(row, cols) : largest<false>(row, cols));
    }
    block_scales(partial, count, nonnegative, row_scale + i0, inv);
    for (std::size_t i = 0; i < count; ++i) {
      const float* in = x + (i0 + i) * x_stride;
      std::uint8_t* out = q + (i0 + i) * q_stride;
      if (nonnegative) {
        quantise_row<true>(in, cols, _mm512_set1_ps(inv[i]), out);
      } else {
        quantise_row<false>(in, cols, _mm512_set1_ps(inv[i]), out);
      }
      if (padded_cols > cols) std::memset(out + cols, zero, padded_cols - cols);
    }
  }
}

}  // namespace pushgn::kernels
