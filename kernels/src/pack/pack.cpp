// Weight packing (layout in pack.hpp) and scalar bf16 conversions.
#include "pushgn/kernels/pack.hpp"

#include <algorithm>
#include <cmath>

#include "scalar-bf16.hpp"

namespace pushgn::kernels {
namespace {

std::size_t round_up(std::size_t x, std::size_t m) { return (x + m - 1) / m * m; }

template <class T, class Convert>
void pack(std::size_t k, std::size_t n, std::size_t nr, std::size_t kpack, const float* w, std::size_t w_stride,
          T* packed, Convert convert) {
  const std::size_t kc = round_up(k, kpack), np = round_up(n, nr);
  for (std::size_t p = 0; p < np; p += nr) {
    T* panel = packed + p * kc;
    for (std::size_t kk = 0; kk < kc; kk += kpack) {
      for (std::size_t j = 0; j < nr; ++j) {
        for (std::size_t q = 0; q < kpack; ++q) {
          const std::size_t col = p + j, row = kk + q;
          panel[kk * nr + j * kpack + q] = convert(col < n && row < k ? w[col * w_stride + row] : 0.0f, col);
        }
      }
    }
  }
}

}  // namespace

std::size_t packed_k(std::size_t k, std::size_t kpack) { return round_up(k, kpack); }

std::size_t packed_n(std::size_t n, std::size_t nr) { return round_up(n, nr); }

std::size_t packed_gemm_size(std::size_t k, std::size_t n, std::size_t nr, std::size_t kpack) {
  return round_up(k, kpack) * round_up(n, nr);
}

void pack_f32_gemm(std::size_t k, std::size_t n, std::size_t nr, const float* w, std::size_t w_stride, float* packed) {
  pack(k, n, nr, 1, w, w_stride, packed, [](float x, std::size_t) { return x; });
}

void pack_f32_gemm_rows(std::size_t k, std::size_t n, std::size_t nr, const float* b, std::size_t b_stride,
                        float* packed) {
  const std::size_t np = round_up(n, nr);
  for (std::size_t p = 0; p < np; p += nr) {
    float* panel = packed + p * k;
    const std::size_t width = n - p < nr ? n - p : nr;
    for (std::size_t i = 0; i < k; ++i) {
      const float* row = b + i * b_stride + p;
      float* out = panel + i * nr;
      for (std::size_t j = 0; j < width; ++j) out[j] = row[j];
      for (std::size_t j = width; j < nr; ++j) out[j] = 0.0f;
    }
  }
}

void pack_bf16_gemm(std::size_t k, std::size_t n, std::size_t nr, const float* w, std::size_t w_stride, bf16* packed) {
  pack(k, n, nr, 2, w, w_stride, packed, [](float x, std::size_t) { return scalar::to_bf16(x); });
}

void pack_s8_gemm(std::size_t k, std::size_t n, std::size_t nr, const float* w, std::size_t w_stride,
                  std::int8_t* packed, float* scale, std::int32_t* colsum) {
  const std::size_t np = round_up(n, nr);
  for (std::size_t j = 0; j < np; ++j) {
    float largest = 0.0f;
    for (std::size_t i = 0; j < n && i < k; ++i) largest = std::max(largest, std::abs(w[j * w_stride + i]));
    scale[j] = largest > 0.0f ? largest / 127.0f : 1.0f;
    colsum[j] = 0;
  }
  const auto quantise = [scale](float x, std::size_t col) {
    return static_cast<std::int8_t>(std::clamp(std::nearbyint(x / scale[col]), -127.0f, 127.0f));
  };
  pack(k, n, nr, 4, w, w_stride, packed, quantise);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < k; ++i) colsum[j] += quantise(w[j * w_stride + i], j);
  }
}

bf16 bf16_from_f32(float x) { return scalar::to_bf16(x); }

float f32_from_bf16(bf16 x) { return scalar::to_f32(x); }

}  // namespace pushgn::kernels
