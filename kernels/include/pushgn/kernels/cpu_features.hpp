// CPU features the kernels are compiled for, read once at run time: the data kernel choice is
// made from (isa.hpp's levels list what each needs; table.cpp's tables what their kernels need).
#pragma once

#include <cstdint>
#include <string>

namespace pushgn::kernels {

// A set of CPU features, one bit each.
using CpuFeatureSet = std::uint32_t;

inline constexpr CpuFeatureSet kCpuFma = 1u << 0;         // vfmadd (FMA3)
inline constexpr CpuFeatureSet kCpuAvx2 = 1u << 1;        // 256-bit integer and float vectors
inline constexpr CpuFeatureSet kCpuAvx512f = 1u << 2;     // 512-bit vectors, mask registers
inline constexpr CpuFeatureSet kCpuAvx512bw = 1u << 3;    // byte and word elements
inline constexpr CpuFeatureSet kCpuAvx512vl = 1u << 4;    // AVX-512 instructions on 128/256-bit vectors
inline constexpr CpuFeatureSet kCpuAvx512bf16 = 1u << 5;  // vdpbf16ps, vcvtneps2bf16
inline constexpr CpuFeatureSet kCpuAvx512vnni = 1u << 6;  // vpdpbusd on 512-bit vectors
inline constexpr CpuFeatureSet kCpuAvxVnni = 1u << 7;     // vpdpbusd, VEX-encoded (256-bit)
inline constexpr int kCpuFeatureCount = 8;

// The features of this CPU whose registers the OS saves; read once (CPUID and XGETBV). Empty off
// x86-64. ($PUSHGN_ISA lowers the level a predictor uses; it never adds features.)
CpuFeatureSet cpu_features();

// Whether this CPU has every feature of `needed`.
inline bool cpu_has(CpuFeatureSet needed) { return (cpu_features() & needed) == needed; }

// The names of a set, space-separated in bit order ("fma avx2 avx512f"); "none" when empty.
std::string cpu_feature_names(CpuFeatureSet set);

}  // namespace pushgn::kernels
