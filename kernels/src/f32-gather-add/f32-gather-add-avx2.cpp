// Row gather with an optional second gathered addend, AVX2.
#include <immintrin.h>

#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {
namespace {

__m256i lanes(std::size_t n) {
  const int count = n >= 8 ? 8 : static_cast<int>(n);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

}  // namespace

void f32_gather_add__avx2(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                          const std::int32_t* a_index, const float* b, std::size_t b_stride,
                          const std::int32_t* b_index, float* out, std::size_t out_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float* x = a + (a_index != nullptr ? static_cast<std::size_t>(a_index[i]) : i) * a_stride;
    const float* y =
        b != nullptr ? b + (b_index != nullptr ? static_cast<std::size_t>(b_index[i]) : i) * b_stride : nullptr;
    float* o = out + i * out_stride;
    for (std::size_t c = 0; c < cols; c += 8) {
      const __m256i m = lanes(cols - c);
      __m256 v = _mm256_maskload_ps(x + c, m);
      if (y != nullptr) v = _mm256_add_ps(v, _mm256_maskload_ps(y + c, m));
      _mm256_maskstore_ps(o + c, m, v);
    }
  }
}

}  // namespace pushgn::kernels
