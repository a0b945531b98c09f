// The kernel tables, one per ISA level. Levels without their own row kernels use the best lower
// level's; bf16 GEMM without bf16 instructions falls back to the portable kernel.
#include "pushgn/kernels/table.hpp"

namespace pushgn::kernels {
namespace {

constexpr KernelTable kScalar{.isa = Isa::scalar,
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
                              .f32_segsum = f32_segsum__scalar,
                              .f32_gather_add = f32_gather_add__scalar,
                              .f32_vadd = f32_vadd__scalar,
                              .f32_bf16_cvt = f32_bf16_cvt__scalar};
#if PUSHGN_KERNELS_X86
constexpr KernelTable kAvx2{.isa = Isa::avx2,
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
                            .f32_segsum = f32_segsum__avx2,
                            .f32_gather_add = f32_gather_add__avx2,
                            .f32_vadd = f32_vadd__avx2,
                            .f32_bf16_cvt = f32_bf16_cvt__scalar};
constexpr KernelTable kAvx512{.isa = Isa::avx512,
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
                              .f32_segsum = f32_segsum__avx512f,
                              .f32_gather_add = f32_gather_add__avx512f,
                              .f32_vadd = f32_vadd__avx512f,
                              .f32_bf16_cvt = f32_bf16_cvt__scalar};
constexpr KernelTable kAvx512Bf16{.isa = Isa::avx512bf16,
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
                                  .f32_segsum = f32_segsum__avx512f,
                                  .f32_gather_add = f32_gather_add__avx512f,
                                  .f32_vadd = f32_vadd__avx512f,
                                  .f32_bf16_cvt = f32_bf16_cvt__avx512bf16};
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
