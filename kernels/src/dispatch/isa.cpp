// Run-time ISA detection. __builtin_cpu_supports reads CPUID and checks that the OS saves the
// wider registers (XGETBV), so a supported level is safe to run.
#include "pushgn/kernels/isa.hpp"

#include <cstring>

namespace pushgn::kernels {
namespace {

Isa detect() {
#if PUSHGN_KERNELS_X86
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const bool avx512 = avx2 && __builtin_cpu_supports("avx512f");
  const bool bf16 = avx512 && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
                    __builtin_cpu_supports("avx512bf16");
  if (bf16) return Isa::avx512bf16;
  if (avx512) return Isa::avx512;
  if (avx2) return Isa::avx2;
#endif
  return Isa::scalar;
}

constexpr const char* kNames[] = {"scalar", "avx2", "avx512", "avx512bf16"};

}  // namespace

Isa best_isa() {
  static const Isa best = detect();
  return best;
}

bool isa_supported(Isa isa) {
  return static_cast<int>(isa) >= 0 && static_cast<int>(isa) <= static_cast<int>(best_isa());
}

const char* isa_name(Isa isa) {
  const int i = static_cast<int>(isa);
  return i >= 0 && i < 4 ? kNames[i] : "unknown";
}

bool parse_isa(const char* name, Isa& out) {
  for (int i = 0; i < 4; ++i) {
    if (name != nullptr && std::strcmp(name, kNames[i]) == 0) {
      out = static_cast<Isa>(i);
      return true;
    }
  }
  return false;
}

}  // namespace pushgn::kernels
