// Instruction-set levels of the kernel library and run-time detection (CPUID).
#pragma once

namespace pushgn::kernels {

// Levels in increasing order; each includes the ones before it.
enum class Isa : int {
  scalar = 0,  // portable C++, any architecture
  avx2,        // x86-64 AVX2 + FMA
  avx512,      // x86-64 AVX-512F
  avx512bf16,  // x86-64 AVX-512F, BW, VL and BF16 (vdpbf16ps, vcvtneps2bf16)
};

// The highest level this CPU and OS support; computed once from CPUID.
Isa best_isa();
// Whether this CPU and OS support `isa`.
bool isa_supported(Isa isa);
// "scalar", "avx2", "avx512" or "avx512bf16".
const char* isa_name(Isa isa);
// Parses an ISA name as isa_name() writes it; false if unknown.
bool parse_isa(const char* name, Isa& out);

}  // namespace pushgn::kernels
