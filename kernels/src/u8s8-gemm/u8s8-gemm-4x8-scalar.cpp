// uint8 x int8 GEMM with int32 sums, 4 rows x 8 columns per tile, portable C++: the int8 path's
// reference and its kernel on CPUs without VNNI. Its epilogue is the one every int8 kernel
// computes, operation for operation (gemm.hpp), so all of them give the same bits.
#include <cmath>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {
namespace {

constexpr std::size_t kMr = 4;
constexpr std::size_t kNr = 8;
constexpr std::size_t kKpack = 4;

}  // namespace

void u8s8_gemm_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const std::uint8_t* a, std::size_t a_stride,
                           const std::int8_t* w, void* c, std::size_t c_stride, const GemmEpilogue& ep,
                           const QuantEpilogue& q) {
  for (std::size_t n0 = 0; n0 < nc; n0 += kNr) {
    const std::size_t cols = nc - n0 < kNr ? nc - n0 : kNr;
    std::int32_t acc[kMr][kNr] = {};
    // Rows past mr read row 0 again and are never stored, so every load is in bounds however the
    // compiler unrolls or vectorises the rows (as bf16-gemm-4x8-scalar.cpp).
    const std::uint8_t* row[kMr];
    for (std::size_t m = 0; m < kMr; ++m) row[m] = a + (m < mr ? m : 0) * a_stride;
    const std::int8_t* wp = w + (n0 / kNr) * kc * kNr;
    for (std::size_t k = 0; k < kc; k += kKpack, wp += kKpack * kNr) {
      for (std::size_t m = 0; m < kMr; ++m) {
        const std::uint8_t* x = row[m] + k;
        for (std::size_t j = 0; j < kNr; ++j) {
          for (std::size_t i = 0; i < kKpack; ++i) acc[m][j] += std::int32_t{x[i]} * wp[j * kKpack + i];
        }
      }
    }
    for (std::size_t m = 0; m < mr; ++m) {
      const float* init =
          ep.init != nullptr ? ep.init + (ep.init_index != nullptr ? ep.init_index[m] : m) * ep.init_stride : nullptr;
      const float* init2 = ep.init2 != nullptr
                               ? ep.init2 + (ep.init2_index != nullptr ? ep.init2_index[m] : m) * ep.init2_stride
                               : nullptr;
      for (std::size_t j = 0; j < cols; ++j) {
        const std::size_t n = n0 + j;
        float start = init != nullptr ? init[n] : 0.0f;
        if (init2 != nullptr) start += init2[n];
        const std::int32_t sum = acc[m][j] + (q.zero_sum != nullptr ? q.zero_sum[n] : 0);
        const float d = q.row_scale != nullptr ? q.dequant[n] * q.row_scale[m] : q.dequant[n];
        const float x = std::fma(d, static_cast<float>(sum), start);
        float y = std::fma(x, ep.scale != nullptr ? ep.scale[n] : 1.0f, ep.shift != nullptr ? ep.shift[n] : 0.0f);
        if (ep.relu && !(y > 0.0f)) y = 0.0f;
        if (q.store_u8) {
          // Clamped in fp32 before the conversion (NaN to 0), as the SIMD kernels do.
          float r = std::nearbyint(y * q.out_inv_scale) + static_cast<float>(q.out_zero);
          r = !(r > 0.0f) ? 0.0f : (r > 255.0f ? 255.0f : r);
          static_cast<std::uint8_t*>(c)[m * c_stride + n] = static_cast<std::uint8_t>(r);
        } else {
          static_cast<float*>(c)[m * c_stride + n] = y;
        }
      }
    }
  }
}

}  // namespace pushgn::kernels
