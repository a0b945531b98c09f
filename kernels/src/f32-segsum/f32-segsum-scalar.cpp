// Segmented / gathered row sums, portable C++.
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

void f32_segsum__scalar(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                        const std::int32_t* offsets, const std::int32_t* index, float* out, std::size_t out_stride) {
  for (std::size_t s = 0; s < segments; ++s) {
    float* o = out + s * out_stride;
    for (std::size_t c = 0; c < cols; ++c) o[c] = 0.0f;
    for (std::int32_t j = offsets[s]; j < offsets[s + 1]; ++j) {
      const float* row = src + static_cast<std::size_t>(index != nullptr ? index[j] : j) * src_stride;
      for (std::size_t c = 0; c < cols; ++c) o[c] += row[c];
    }
  }
}

}  // namespace pushgn::kernels
