// CPU feature detection. __builtin_cpu_supports reads CPUID and checks that the OS saves the
// wider registers (XGETBV), so a feature it reports is safe to use.
#include "pushgn/kernels/cpu_features.hpp"

#if PUSHGN_KERNELS_X86
#include <cpuid.h>
#endif

namespace pushgn::kernels {
namespace {

constexpr const char* kFeatureNames[kCpuFeatureCount] = {"fma",      "avx2",       "avx512f",    "avx512bw",
                                                         "avx512vl", "avx512bf16", "avx512vnni", "avxvnni"};

CpuFeatureSet detect() {
  CpuFeatureSet f = 0;
#if PUSHGN_KERNELS_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("fma")) f |= kCpuFma;
  if (__builtin_cpu_supports("avx2")) f |= kCpuAvx2;
  if (__builtin_cpu_supports("avx512f")) f |= kCpuAvx512f;
  if (__builtin_cpu_supports("avx512bw")) f |= kCpuAvx512bw;
  if (__builtin_cpu_supports("avx512vl")) f |= kCpuAvx512vl;
  if (__builtin_cpu_supports("avx512bf16")) f |= kCpuAvx512bf16;
  if (__builtin_cpu_supports("avx512vnni")) f |= kCpuAvx512vnni;
  // Clang 14's __builtin_cpu_supports does not know "avxvnni": CPUID leaf 7, subleaf 1, EAX bit 4,
  // usable where the OS saves the ymm registers (which the avx2 answer above includes).
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if ((f & kCpuAvx2) != 0 && __get_cpuid_count(7, 1, &eax, &ebx, &ecx, &edx) != 0 && (eax & (1u << 4)) != 0) {
    f |= kCpuAvxVnni;
  }
#endif
  return f;
}

}  // namespace

CpuFeatureSet cpu_features() {
  static const CpuFeatureSet features = detect();
  return features;
}

std::string cpu_feature_names(CpuFeatureSet set) {
  std::string out;
  for (int i = 0; i < kCpuFeatureCount; ++i) {
    if ((set & (1u << i)) == 0) continue;
    if (!out.empty()) out += ' ';
    out += kFeatureNames[i];
  }
  return out.empty() ? "none" : out;
}

}  // namespace pushgn::kernels
