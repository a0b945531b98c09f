// fp32 GEMM, 4 rows x 8 columns per tile, portable C++ (the fallback on any architecture).
#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 4;
constexpr std::size_t kNr = 8;

}  // namespace

void f32_gemm_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                          const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep) {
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
    const float* wp = w + (n0 / kNr) * kc * kNr;
    for (std::size_t k = 0; k < kc; ++k, wp += kNr) {
      for (std::size_t m = 0; m < kMr; ++m) {
        const float x = m < mr ? a[m * a_stride + k] : 0.0f;
        for (std::size_t j = 0; j < kNr; ++j) acc[m][j] += x * wp[j];
      }
    }
    for (std::size_t m = 0; m < mr; ++m) {
      for (std::size_t j = 0; j < cols; ++j) {
        float y = acc[m][j] * (ep.scale != nullptr ? ep.scale[n0 + j] : 1.0f) +
                  (ep.shift != nullptr ? ep.shift[n0 + j] : 0.0f);
        if (ep.relu && !(y > 0.0f)) y = 0.0f;
        c[m * c_stride + n0 + j] = y;
      }
    }
  }
}

}  // namespace pushgn::kernels
