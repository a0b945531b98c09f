// fp32 to bf16 rows (round to nearest even), AVX-512 BF16 (vcvtneps2bf16).
#include <immintrin.h>

#include <cstring>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

__m256i as_bits(__m256bh x) {
  __m256i y;
  std::memcpy(&y, &x, sizeof y);
  return y;
}

}  // namespace

void f32_bf16_cvt__avx512bf16(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, bf16* out,
                              std::size_t out_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float* xi = x + i * x_stride;
    bf16* oi = out + i * out_stride;
    for (std::size_t c = 0; c < cols; c += 16) {
      const __mmask16 m = lanes(cols - c);
      _mm256_mask_storeu_epi16(oi + c, m, as_bits(_mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(m, xi + c))));
    }
  }
}

}  // namespace pushgn::kernels
