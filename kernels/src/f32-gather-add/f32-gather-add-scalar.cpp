// Row gather with an optional second gathered addend, portable C++.
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

void f32_gather_add__scalar(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                            const std::int32_t* a_index, const float* b, std::size_t b_stride,
                            const std::int32_t* b_index, float* out, std::size_t out_stride) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float* x =
        a + static_cast<std::size_t>(a_index != nullptr ? a_index[i] : static_cast<std::int32_t>(i)) * a_stride;
    float* o = out + i * out_stride;
    if (b == nullptr) {
      for (std::size_t c = 0; c < cols; ++c) o[c] = x[c];
      continue;
    }
    const float* y =
        b + static_cast<std::size_t>(b_index != nullptr ? b_index[i] : static_cast<std::int32_t>(i)) * b_stride;
    for (std::size_t c = 0; c < cols; ++c) o[c] = x[c] + y[c];
  }
}

}  // namespace pushgn::kernels
