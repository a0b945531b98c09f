// ISA levels from the CPU's feature flags (cpu_features.cpp reads them once).
#include "pushgn/kernels/isa.hpp"

#include <cstring>

namespace pushgn::kernels {
namespace {

constexpr const char* kNames[kIsaCount] = {"scalar", "avx2", "avx512", "avx512bf16"};

Isa detect() {
  Isa best = Isa::scalar;
  for (int i = 1; i < kIsaCount && cpu_has(isa_features(static_cast<Isa>(i))); ++i) best = static_cast<Isa>(i);
  return best;
}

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
  return i >= 0 && i < kIsaCount ? kNames[i] : "unknown";
}

bool parse_isa(const char* name, Isa& out) {
  for (int i = 0; i < kIsaCount; ++i) {
    if (name != nullptr && std::strcmp(name, kNames[i]) == 0) {
      out = static_cast<Isa>(i);
      return true;
    }
  }
  return false;
}

}  // namespace pushgn::kernels
