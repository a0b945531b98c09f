// ISA levels as data: the feature flags read once, each level and table listing what it needs,
// checked against the kernel's own account of the CPU (/proc/cpuinfo) where there is one.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "pushgn/kernels/table.hpp"

namespace pushgn::kernels {
namespace {

// The flags of the first processor in /proc/cpuinfo; empty where the file is absent.
std::set<std::string> proc_cpuinfo_flags() {
  std::ifstream in("/proc/cpuinfo");
  std::set<std::string> flags;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line.substr(line.find(':') + 1));
    for (std::string w; words >> w;) flags.insert(w);
    break;
  }
  return flags;
}

TEST(CpuFeatures, NamesListTheSetInBitOrder) {
  EXPECT_EQ(cpu_feature_names(0), "none");
  EXPECT_EQ(cpu_feature_names(kCpuAvx512f | kCpuFma), "fma avx512f");
  EXPECT_EQ(cpu_feature_names(kCpuAvxVnni | kCpuAvx512bf16), "avx512bf16 avxvnni");
  EXPECT_EQ(cpu_features(), cpu_features());  // read once
}

TEST(CpuFeatures, AgreeWithProcCpuinfo) {
  const std::set<std::string> flags = proc_cpuinfo_flags();
  if (flags.empty()) GTEST_SKIP() << "no /proc/cpuinfo flags on this system";
#if !PUSHGN_KERNELS_X86
  EXPECT_EQ(cpu_features(), 0u);
#else
  // Linux hides a feature whose registers it does not save, like XGETBV does for CPUID.
  const std::pair<CpuFeatureSet, const char*> names[] = {{kCpuFma, "fma"},
                                                         {kCpuAvx2, "avx2"},
                                                         {kCpuAvx512f, "avx512f"},
                                                         {kCpuAvx512bw, "avx512bw"},
                                                         {kCpuAvx512vl, "avx512vl"},
                                                         {kCpuAvx512bf16, "avx512_bf16"},
                                                         {kCpuAvx512vnni, "avx512_vnni"},
                                                         {kCpuAvxVnni, "avx_vnni"}};
  for (const auto& [bit, name] : names) {
    EXPECT_EQ(cpu_has(bit), flags.count(name) == 1)
        << name << " (features: " << cpu_feature_names(cpu_features()) << ")";
  }
#endif
}

TEST(CpuFeatures, LevelsAreNestedAndChosenFromTheFlags) {
  Isa highest = Isa::scalar;
  for (int i = 0; i < kIsaCount; ++i) {
    const Isa isa = static_cast<Isa>(i);
    if (i > 0) {
      const CpuFeatureSet below = isa_features(static_cast<Isa>(i - 1));
      EXPECT_EQ(isa_features(isa) & below, below) << isa_name(isa) << " needs what the level below needs";
    }
    EXPECT_EQ(isa_supported(isa), cpu_has(isa_features(isa))) << isa_name(isa);
    if (cpu_has(isa_features(isa))) highest = isa;
  }
  EXPECT_EQ(best_isa(), highest);
}

TEST(CpuFeatures, EachTableNeedsOnlyItsLevelsFeatures) {
  for (int i = 0; i < kIsaCount; ++i) {
    const Isa isa = static_cast<Isa>(i);
    if (!isa_supported(isa)) continue;
    const KernelTable& t = kernel_table(isa);
    EXPECT_EQ(t.isa, isa);
    EXPECT_EQ(t.needs & ~isa_features(isa), 0u) << isa_name(isa);
    EXPECT_TRUE(cpu_has(t.needs)) << isa_name(isa);
  }
  EXPECT_EQ(kernel_table(Isa::scalar).needs, 0u);
}

}  // namespace
}  // namespace pushgn::kernels
