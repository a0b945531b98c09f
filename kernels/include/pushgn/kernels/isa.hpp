// Instruction-set levels of the kernel library, each defined by the CPU features it needs.
#pragma once

#include "pushgn/kernels/cpu_features.hpp"

namespace pushgn::kernels {

// Levels in increasing order; each needs the features of the ones before it and more.
enum class Isa : int {
  scalar = 0,  // portable C++, any architecture
  avx2,        // x86-64 AVX2 + FMA
  avx512,      // x86-64 AVX-512F (+ FMA)
  avx512bf16,  // x86-64 AVX-512F, BW, VL, BF16 (vdpbf16ps, vcvtneps2bf16) and VNNI (vpdpbusd)
};
inline constexpr int kIsaCount = 4;

// The CPU features level `isa` needs: what its kernel table's kernels are compiled for.
constexpr CpuFeatureSet isa_features(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return 0;
    case Isa::avx2:
      return kCpuAvx2 | kCpuFma;
    case Isa::avx512:
      return kCpuAvx2 | kCpuFma | kCpuAvx512f;
    case Isa::avx512bf16:
      // Every CPU with AVX512_BF16 so far has AVX512_VNNI too (Cooper Lake, Sapphire Rapids, Zen 4
      // and 5), so the int8 kernels live at this level rather than at one of their own.
      return kCpuAvx2 | kCpuFma | kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl | kCpuAvx512bf16 | kCpuAvx512vnni;
  }
  return ~CpuFeatureSet{0};  // not a level: nothing has every feature
}

// The highest level whose features this CPU has (and every lower level's); chosen once.
Isa best_isa();
// Whether this CPU has the features of `isa`.
bool isa_supported(Isa isa);
// "scalar", "avx2", "avx512" or "avx512bf16".
const char* isa_name(Isa isa);
// Parses an ISA name as isa_name() writes it; false if unknown.
bool parse_isa(const char* name, Isa& out);

}  // namespace pushgn::kernels
