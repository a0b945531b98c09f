// bf16 GEMM with fp32 accumulation, 4 rows x 8 columns per tile, portable C++: the bf16 path on
// CPUs without bf16 instructions (correct, not fast). Products of two bf16 are exact in fp32, so
// each step rounds once, as vdpbf16ps does.
#include "pushgn/kernels/gemm.hpp"
#include "scalar-bf16.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 4;
constexpr std::size_t kNr = 8;

}  // namespace

void bf16_gemm_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride,
                           const bf16* w, void* c, std::size_t c_stride, const GemmEpilogue& ep) {
  for (std::size_t n0 = 0; n0 < nc; n0 += kNr) {
    const std::size_t cols = nc - n0 < kNr ? nc - n0 : kNr;
    float acc[kMr][kNr] = {};
    for (std::size_t m = 0; m < mr && ep.init != nullptr; ++m) {
      const float* x = ep.init + (ep.init_index != nullptr ? ep.init_index[m] : m) * ep.init_stride + n0;
      for (std::size_t j = 0; j < cols; ++j) acc[m][j] = x[j];
      if (ep.init2 == nullptr) continue;
      const float* y = ep.init2 + (ep.init2_index != nullptr ? ep.init2_index[m] : m) * ep.init2_stride + n0;
      for (std::size_t j = 0; j < cols; ++j) acc[m][j] += y[j];
    }
    // Rows past mr read row 0 again and are never stored: GCC 12 at -O3 vectorises this loop across
    // the rows and then loads a row past mr (read past the buffer's end in the avx2 bf16 path, found
    // by valgrind), so every row pointer is kept valid whatever the compiler does with the loop.
    const bf16* row[kMr];
    for (std::size_t m = 0; m < kMr; ++m) row[m] = a + (m < mr ? m : 0) * a_stride;
    const bf16* wp = w + (n0 / kNr) * kc * kNr;
    for (std::size_t k = 0; k < kc; k += 2, wp += 2 * kNr) {
      for (std::size_t m = 0; m < kMr; ++m) {
        const float x0 = scalar::to_f32(row[m][k]), x1 = scalar::to_f32(row[m][k + 1]);
        for (std::size_t j = 0; j < kNr; ++j) {
          acc[m][j] += x0 * scalar::to_f32(wp[2 * j]);
          acc[m][j] += x1 * scalar::to_f32(wp[2 * j + 1]);
        }
      }
    }
    for (std::size_t m = 0; m < mr; ++m) {
      for (std::size_t j = 0; j < cols; ++j) {
        float y = acc[m][j] * (ep.scale != nullptr ? ep.scale[n0 + j] : 1.0f) +
                  (ep.shift != nullptr ? ep.shift[n0 + j] : 0.0f);
        if (ep.relu && !(y > 0.0f)) y = 0.0f;
        if (ep.store_bf16) {
          static_cast<bf16*>(c)[m * c_stride + n0 + j] = scalar::to_bf16(y);
        } else {
          static_cast<float*>(c)[m * c_stride + n0 + j] = y;
        }
      }
    }
  }
}

}  // namespace pushgn::kernels
