// Row gather with an optional second gathered addend, AVX-512F.
#include <immintrin.h>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__mmask16 lanes(std::size_t n) { return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u); }

}  // namespace

void f32_gather_add__avx512f(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                             const std::int32_t* a_index, const float* b, std::size_t b_stride,
                             const std::int32_t* b_index, float* out, std::size_t out_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float* x = a + (a_index != nullptr ? static_cast<std::size_t>(a_index[i]) : i) * a_stride;
    const float* y =
        b != nullptr ? b + (b_index != nullptr ? static_cast<std::size_t>(b_index[i]) : i) * b_stride : nullptr;
    float* o = out + i * out_stride;
    for (std::size_t c = 0; c < cols; c += 16) {
      const __mmask16 m = lanes(cols - c);
      __m512 v = _mm512_maskz_loadu_ps(m, x + c);
      if (y != nullptr) v = _mm512_add_ps(v, _mm512_maskz_loadu_ps(m, y + c));
      _mm512_mask_storeu_ps(o + c, m, v);
    }
  }
}

}  // namespace pushgn::kernels
