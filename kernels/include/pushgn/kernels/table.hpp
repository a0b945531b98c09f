// The kernel table: one set of micro-kernels per ISA level, chosen at run time.
#pragma once

#include "pushgn/kernels/gemm.hpp"
#include "pushgn/kernels/isa.hpp"
#include "pushgn/kernels/rows.hpp"

namespace pushgn::kernels {

struct KernelTable {
  Isa isa;
  CpuFeatureSet needs;  // the CPU features its kernels are compiled for: within isa_features(isa)
  F32GemmFn f32_gemm;
  int f32_gemm_mr, f32_gemm_nr;  // tile of f32_gemm (KPACK 1)
  F32GemmFn f32_gemm_one_row;    // for mr = 1, same packing and the same results as f32_gemm
  F32GemmTnFn f32_gemm_tn;       // C (+)= A^T B on unpacked k-major operands, one tile
  int f32_gemm_tn_mr, f32_gemm_tn_nr;
  Bf16GemmFn bf16_gemm;
  int bf16_gemm_mr, bf16_gemm_nr;  // tile of bf16_gemm (KPACK 2)
  Bf16GemmFn bf16_gemm_one_row;    // for mr = 1, same packing and the same results as bf16_gemm
  U8S8GemmFn u8s8_gemm;
  int u8s8_gemm_mr, u8s8_gemm_nr;  // tile of u8s8_gemm (KPACK 4)
  F32SegsumFn f32_segsum;
  F32GatherAddFn f32_gather_add;
  F32VaddFn f32_vadd;
  F32Bf16CvtFn f32_bf16_cvt;
  F32U8QuantFn f32_u8_quant;
  F32VaddU8QuantFn f32_vadd_u8_quant;
};

// The kernels of level `isa`; isa must be supported (isa_supported), or the program may fault.
const KernelTable& kernel_table(Isa isa);
// kernel_table(best_isa()), chosen once.
const KernelTable& best_kernel_table();

}  // namespace pushgn::kernels
