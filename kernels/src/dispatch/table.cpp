// The kernel tables, one per ISA level. Levels without their own row kernels use the best lower
// level's; bf16 and int8 GEMM without bf16 / VNNI instructions fall back to the portable kernels.
#include "pushgn/kernels/table.hpp"

namespace pushgn::kernels {
namespace {

// What each family of kernel files is compiled for (kernels/CMakeLists.txt), so what it needs.
constexpr CpuFeatureSet kAvx2Kernels = kCpuAvx2 | kCpuFma;
constexpr CpuFeatureSet kAvx512fKernels = kCpuAvx512f | kCpuFma;
constexpr CpuFeatureSet kAvx512Bf16Kernels = kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl | kCpuAvx512bf16 | kCpuFma;
constexpr CpuFeatureSet kAvx512BwKernels = kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl | kCpuFma;
constexpr CpuFeatureSet kAvx512VnniKernels = kCpuAvx512f | kCpuAvx512bw | kCpuAvx512vl | kCpuAvx512vnni | kCpuFma;

constexpr KernelTable kScalar{.isa = Isa::scalar,
                              .needs = 0,
                              .f32_gemm = f32_gemm_4x8__scalar,
                              .f32_gemm_mr = 4,
                              .f32_gemm_nr = 8,
                              .f32_gemm_one_row = f32_gemm_4x8__scalar,
                              .f32_gemm_tn = f32_gemm_tn_4x8__scalar,
                              .f32_gemm_tn_mr = 4,
                              .f32_gemm_tn_nr = 8,
                              .bf16_gemm = bf16_gemm_4x8__scalar,
                              .bf16_gemm_mr = 4,
                              .bf16_gemm_nr = 8,
                              .bf16_gemm_one_row = bf16_gemm_4x8__scalar,
                              .u8s8_gemm = u8s8_gemm_4x8__scalar,
                              .u8s8_gemm_mr = 4,
                              .u8s8_gemm_nr = 8,
                              .f32_segsum = f32_segsum__scalar,
                              .f32_gather_add = f32_gather_add__scalar,
                              .f32_vadd = f32_vadd__scalar,
                              .f32_bf16_cvt = f32_bf16_cvt__scalar,
                              .f32_u8_quant = f32_u8_quant__scalar,
                              .f32_vadd_u8_quant = f32_vadd_u8_quant__scalar};
#if PUSHGN_KERNELS_X86
constexpr KernelTable kAvx2{.isa = Isa::avx2,
                            .needs = kAvx2Kernels,
                            .f32_gemm = f32_gemm_6x16__avx2_fma,
                            .f32_gemm_mr = 6,
                            .f32_gemm_nr = 16,
                            .f32_gemm_one_row = f32_gemm_6x16__avx2_fma,
                            .f32_gemm_tn = f32_gemm_tn_6x16__avx2_fma,
                            .f32_gemm_tn_mr = 6,
                            .f32_gemm_tn_nr = 16,
                            .bf16_gemm = bf16_gemm_4x8__scalar,
                            .bf16_gemm_mr = 4,
                            .bf16_gemm_nr = 8,
                            .bf16_gemm_one_row = bf16_gemm_4x8__scalar,
                            .u8s8_gemm = u8s8_gemm_4x8__scalar,
                            .u8s8_gemm_mr = 4,
                            .u8s8_gemm_nr = 8,
                            .f32_segsum = f32_segsum__avx2,
                            .f32_gather_add = f32_gather_add__avx2,
                            .f32_vadd = f32_vadd__avx2,
                            .f32_bf16_cvt = f32_bf16_cvt__scalar,
                            .f32_u8_quant = f32_u8_quant__scalar,
                            .f32_vadd_u8_quant = f32_vadd_u8_quant__scalar};
constexpr KernelTable kAvx512{.isa = Isa::avx512,
                              .needs = kAvx512fKernels,
                              .f32_gemm = f32_gemm_8x32__avx512f,
                              .f32_gemm_mr = 8,
                              .f32_gemm_nr = 32,
                              .f32_gemm_one_row = f32_gemm_1x128__avx512f,
                              .f32_gemm_tn = f32_gemm_tn_8x32__avx512f,
                              .f32_gemm_tn_mr = 8,
                              .f32_gemm_tn_nr = 32,
                              .bf16_gemm = bf16_gemm_4x8__scalar,
                              .bf16_gemm_mr = 4,
                              .bf16_gemm_nr = 8,
                              .bf16_gemm_one_row = bf16_gemm_4x8__scalar,
                              .u8s8_gemm = u8s8_gemm_4x8__scalar,
                              .u8s8_gemm_mr = 4,
                              .u8s8_gemm_nr = 8,
                              .f32_segsum = f32_segsum__avx512f,
                              .f32_gather_add = f32_gather_add__avx512f,
                              .f32_vadd = f32_vadd__avx512f,
                              .f32_bf16_cvt = f32_bf16_cvt__scalar,
                              .f32_u8_quant = f32_u8_quant__scalar,
                              .f32_vadd_u8_quant = f32_vadd_u8_quant__scalar};
constexpr KernelTable kAvx512Bf16{.isa = Isa::avx512bf16,
                                  .needs = kAvx512fKernels | kAvx512Bf16Kernels | kAvx512BwKernels | kAvx512VnniKernels,
                                  .f32_gemm = f32_gemm_8x32__avx512f,
                                  .f32_gemm_mr = 8,
                                  .f32_gemm_nr = 32,
                                  .f32_gemm_one_row = f32_gemm_1x128__avx512f,
                                  .f32_gemm_tn = f32_gemm_tn_8x32__avx512f,
                                  .f32_gemm_tn_mr = 8,
                                  .f32_gemm_tn_nr = 32,
                                  .bf16_gemm = bf16_gemm_8x32__avx512bf16,
                                  .bf16_gemm_mr = 8,
                                  .bf16_gemm_nr = 32,
                                  .bf16_gemm_one_row = bf16_gemm_1x128__avx512bf16,
                                  .u8s8_gemm = u8s8_gemm_8x32__avx512vnni,
                                  .u8s8_gemm_mr = 8,
                                  .u8s8_gemm_nr = 32,
                                  .f32_segsum = f32_segsum__avx512f,
                                  .f32_gather_add = f32_gather_add__avx512f,
                                  .f32_vadd = f32_vadd__avx512f,
                                  .f32_bf16_cvt = f32_bf16_cvt__avx512bf16,
                                  .f32_u8_quant = f32_u8_quant__avx512bw,
                                  .f32_vadd_u8_quant = f32_vadd_u8_quant__avx512bw};
#endif

// A table may only use kernels its level's features cover.
constexpr bool within_level(const KernelTable& t) { return (t.needs & ~isa_features(t.isa)) == 0; }
static_assert(within_level(kScalar));
#if PUSHGN_KERNELS_X86
static_assert(within_level(kAvx2) && within_level(kAvx512) && within_level(kAvx512Bf16));
#endif

}  // namespace

const KernelTable& kernel_table(Isa isa) {
  switch (isa) {
#if PUSHGN_KERNELS_X86
    case Isa::avx2:
      return kAvx2;
    case Isa::avx512:
      return kAvx512;
    case Isa::avx512bf16:
      return kAvx512Bf16;
#endif
    default:
      return kScalar;
  }
}

const KernelTable& best_kernel_table() {
  static const KernelTable& table = kernel_table(best_isa());
  return table;
}

}  // namespace pushgn::kernels
