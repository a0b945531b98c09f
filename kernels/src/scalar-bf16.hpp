// bf16 conversions for files compiled without ISA flags (scalar kernels, packing) only: an ISA
// file including this would emit these inline functions with its own target flags.
#pragma once

#include <cstdint>
#include <cstring>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels::scalar {

inline bf16 to_bf16(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  if ((bits & 0x7FFFFFFFu) > 0x7F800000u) return static_cast<bf16>((bits >> 16) | 0x0040u);  // quiet NaN
  bits += 0x7FFFu + ((bits >> 16) & 1u);                                                     // nearest even
  return static_cast<bf16>(bits >> 16);
}

inline float to_f32(bf16 x) {
  const std::uint32_t bits = static_cast<std::uint32_t>(x) << 16;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

}  // namespace pushgn::kernels::scalar
