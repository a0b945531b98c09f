// fp32 C (+)= A^T B, 4 x 8 tile, portable C++: the plain version of the k-major kernels, one
// float sum per element in ascending k like the SIMD ones (FMA contraction aside).
#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {

void f32_gemm_tn_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                             const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate) {
  constexpr std::size_t kMr = 4, kNr = 8;
  float acc[kMr][kNr] = {};
  for (std::size_t k = 0; k < kc; ++k) {
    const float* ak = a + k * a_stride;
    const float* bk = b + k * b_stride;
    for (std::size_t m = 0; m < mr; ++m) {
      for (std::size_t n = 0; n < nc; ++n) acc[m][n] += ak[m] * bk[n];
    }
  }
  for (std::size_t m = 0; m < mr; ++m) {
    for (std::size_t n = 0; n < nc; ++n) c[m * c_stride + n] = (accumulate ? c[m * c_stride + n] : 0.0f) + acc[m][n];
  }
}

}  // namespace pushgn::kernels
