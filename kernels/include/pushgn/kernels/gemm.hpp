// Dense-layer micro-kernels on packed weights with a fused epilogue.
//
// Every GEMM micro-kernel computes, for rows m < mr (mr <= its MR) and columns n < nc,
//   c[m][n] = epilogue(s[m][n] + sum_k a[m][k] * W[k][n]),
//   epilogue(x) = max(0, scale[n] * x + shift[n]) with relu, scale[n] * x + shift[n] without,
// where the start value s is 0, or init[i(m)][n], or init[i(m)][n] + init2[i2(m)][n], with
// i(m) = init_index ? init_index[m] : m (i2 likewise): start values gathered by row index, e.g.
// per-node terms summed into per-edge rows. W is packed by pack_f32_gemm / pack_bf16_gemm for
// the kernel's NR (pack.hpp); scale and shift hold at least nc rounded up to NR values. The sum
// over k runs in ascending k order for every row, so a row's result does not depend on mr or on
// the other rows (determinism). Strides are in elements. init may alias c when not indexed.
//
// These headers hold declarations and plain structs only: ISA files are compiled with their own
// target flags, and an inline function defined here would be emitted by each of them and could
// be linked from a file the CPU cannot run.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pushgn::kernels {

// bf16 values are stored as their 16 bits (the high half of an IEEE float).
using bf16 = std::uint16_t;

struct GemmEpilogue {
  const float* scale = nullptr;              // per column; null: 1
  const float* shift = nullptr;              // per column; null: 0
  const float* init = nullptr;               // start values of the sums (fp32 rows); null: 0
  std::size_t init_stride = 0;               // elements between init rows
  const std::int32_t* init_index = nullptr;  // init row of each output row; null: row m
  const float* init2 = nullptr;              // a second source added to init (needs init); null: none
  std::size_t init2_stride = 0;
  const std::int32_t* init2_index = nullptr;
  bool relu = false;        // clamp at zero after scale and shift
  bool store_bf16 = false;  // bf16 kernels only: c is bf16 (rounded to nearest even), else fp32
};

// fp32 inputs and weights, fp32 output; KPACK = 1, kc = K.
using F32GemmFn = void (*)(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                           const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep);
// bf16 inputs and weights, fp32 accumulation; KPACK = 2: kc is even and a[m][K..kc) must be
// finite (weights there are zero). c is float* or bf16* as ep.store_bf16 says.
using Bf16GemmFn = void (*)(std::size_t mr, std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride,
                            const bf16* w, void* c, std::size_t c_stride, const GemmEpilogue& ep);

// Quantised products (the int8 path): uint8 activations with a zero point z (0 for values after a
// ReLU, 128 for signed ones), int8 weights packed with KPACK = 4 by pack_s8_gemm, int32 sums
// (exact, so independent of their order). GemmEpilogue's start values, scale, shift and ReLU then
// act on
//   x[m][n] = s[m][n] + (dequant[n] row_scale[m]) (sum_k a[m][k] Wq[k][n] + zero_sum[n]),
// with dequant[n] the weight scale of column n (times a static activation scale, if any),
// row_scale[m] the activation scale of row m and zero_sum[n] = -z sum_k Wq[k][n] (x is the product
// of the dequantised values): one fp32 multiply, then fused multiply-adds; the result is
// stored as fp32, or (store_u8) as uint8 clamp(round(y * out_inv_scale) + out_zero, 0, 255), the
// next quantised layer's input (rounding to nearest even). The same operations in the same order
// on every ISA: every kernel gives the same bits.
struct QuantEpilogue {
  const float* dequant = nullptr;          // per column, at least nc rounded up to NR values
  const std::int32_t* zero_sum = nullptr;  // per column, as dequant; null: 0
  const float* row_scale = nullptr;        // per output row m < mr; null: 1
  bool store_u8 = false;
  float out_inv_scale = 1.0f;
  std::int32_t out_zero = 0;
};

// uint8 activations, int8 weights; KPACK = 4: kc is a multiple of 4 and a[m][0..kc) must be
// readable (weights at k >= K are zero). c is float* or uint8_t* as q.store_u8 says; unlike the
// fp32 kernels', init must not alias c.
using U8S8GemmFn = void (*)(std::size_t mr, std::size_t nc, std::size_t kc, const std::uint8_t* a, std::size_t a_stride,
                            const std::int8_t* w, void* c, std::size_t c_stride, const GemmEpilogue& ep,
                            const QuantEpilogue& q);

// C (+)= A^T B for one tile, m < mr (<= the kernel's MR), n < nc (<= its NR), both operands
// k-major and unpacked: c[m][n] = (accumulate ? c[m][n] : 0) + sum_k a[k][m] * b[k][n], with
// a[k][m] at a + k a_stride + m and b[k][n] at b + k b_stride + n; the sum over k runs in
// ascending k in its own accumulator and is added to c at the end. The weight gradient
// dW = dY^T X of training, read from dY and X as they are (no transpose, no packing).
using F32GemmTnFn = void (*)(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                             const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate);

void f32_gemm_tn_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                             const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate);
void f32_gemm_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                          const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep);
void u8s8_gemm_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const std::uint8_t* a, std::size_t a_stride,
                           const std::int8_t* w, void* c, std::size_t c_stride, const GemmEpilogue& ep,
                           const QuantEpilogue& q);
void bf16_gemm_4x8__scalar(std::size_t mr, std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride,
                           const bf16* w, void* c, std::size_t c_stride, const GemmEpilogue& ep);
#if PUSHGN_KERNELS_X86
void f32_gemm_6x16__avx2_fma(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                             const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep);
void f32_gemm_tn_6x16__avx2_fma(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                                const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate);
void f32_gemm_tn_8x32__avx512f(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                               const float* b, std::size_t b_stride, float* c, std::size_t c_stride, bool accumulate);
void f32_gemm_1x128__avx512f(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                             const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep);
void f32_gemm_8x32__avx512f(std::size_t mr, std::size_t nc, std::size_t kc, const float* a, std::size_t a_stride,
                            const float* w, float* c, std::size_t c_stride, const GemmEpilogue& ep);
void bf16_gemm_1x128__avx512bf16(std::size_t mr, std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride,
                                 const bf16* w, void* c, std::size_t c_stride, const GemmEpilogue& ep);
void bf16_gemm_8x32__avx512bf16(std::size_t mr, std::size_t nc, std::size_t kc, const bf16* a, std::size_t a_stride,
                                const bf16* w, void* c, std::size_t c_stride, const GemmEpilogue& ep);
void u8s8_gemm_8x32__avx512vnni(std::size_t mr, std::size_t nc, std::size_t kc, const std::uint8_t* a,
                                std::size_t a_stride, const std::int8_t* w, void* c, std::size_t c_stride,
                                const GemmEpilogue& ep, const QuantEpilogue& q);
#endif

}  // namespace pushgn::kernels
