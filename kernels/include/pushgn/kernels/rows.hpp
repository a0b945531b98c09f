// Row kernels: segmented and gathered row sums (graph aggregation), gathers, adds, conversions.
// Plain pointers, strides in elements, sizes; nothing here knows what a row stands for.
// Declarations only, for the reason given in gemm.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {

// out[s][c] = sum over j in [offsets[s], offsets[s+1]) of src[index ? index[j] : j][c], summed in
// ascending j; an empty segment gives 0. With index = null this is a segmented sum of contiguous
// rows, with an index it is a sparse (CSR) matrix of ones times src.
using F32SegsumFn = void (*)(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                             const std::int32_t* offsets, const std::int32_t* index, float* out,
                             std::size_t out_stride);
// out[i][c] = a[ia(i)][c] + b[ib(i)][c] with ia(i) = a_index ? a_index[i] : i (same for b);
// b = null adds nothing. out may alias a or b only row for row (ia(i) = i).
using F32GatherAddFn = void (*)(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                                const std::int32_t* a_index, const float* b, std::size_t b_stride,
                                const std::int32_t* b_index, float* out, std::size_t out_stride);
// y[i][c] += x[i][c].
using F32VaddFn = void (*)(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                           std::size_t y_stride);
// out[i][c] = bf16(x[i][c]), rounded to nearest even.
using F32Bf16CvtFn = void (*)(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, bf16* out,
                              std::size_t out_stride);
// Quantises rows for the int8 GEMM kernels, each with its own scale: with m = max_c |x[i][c]|
// (max_c x[i][c] when nonnegative), row_scale[i] = m / 127 and q = round(x / row_scale) + 128
// (signed values, zero point 128), or m / 255 and q = round(x / row_scale) (nonnegative, zero
// point 0); a row of zeros gets scale 1. Columns [cols, padded_cols) get the zero point. Rounds
// to nearest even after a multiplication by 1 / row_scale; the same bits on every ISA. x is finite.
using F32U8QuantFn = void (*)(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                              std::size_t x_stride, bool nonnegative, std::uint8_t* q, std::size_t q_stride,
                              float* row_scale);
// y[i][c] += x[i][c], then the rows of y quantised as F32U8QuantFn with nonnegative = false
// (q, row_scale): the residual update of a latent the next int8 layer reads. y's sums finite.
using F32VaddU8QuantFn = void (*)(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                                  std::size_t x_stride, float* y, std::size_t y_stride, std::uint8_t* q,
                                  std::size_t q_stride, float* row_scale);

void f32_u8_quant__scalar(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                          std::size_t x_stride, bool nonnegative, std::uint8_t* q, std::size_t q_stride,
                          float* row_scale);
void f32_segsum__scalar(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                        const std::int32_t* offsets, const std::int32_t* index, float* out, std::size_t out_stride);
void f32_gather_add__scalar(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                            const std::int32_t* a_index, const float* b, std::size_t b_stride,
                            const std::int32_t* b_index, float* out, std::size_t out_stride);
void f32_vadd__scalar(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                      std::size_t y_stride);
void f32_vadd_u8_quant__scalar(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                               std::size_t x_stride, float* y, std::size_t y_stride, std::uint8_t* q,
                               std::size_t q_stride, float* row_scale);
void f32_bf16_cvt__scalar(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, bf16* out,
                          std::size_t out_stride);
#if PUSHGN_KERNELS_X86
void f32_segsum__avx2(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                      const std::int32_t* offsets, const std::int32_t* index, float* out, std::size_t out_stride);
void f32_gather_add__avx2(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                          const std::int32_t* a_index, const float* b, std::size_t b_stride,
                          const std::int32_t* b_index, float* out, std::size_t out_stride);
void f32_vadd__avx2(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                    std::size_t y_stride);
void f32_segsum__avx512f(std::size_t segments, std::size_t cols, const float* src, std::size_t src_stride,
                         const std::int32_t* offsets, const std::int32_t* index, float* out, std::size_t out_stride);
void f32_gather_add__avx512f(std::size_t rows, std::size_t cols, const float* a, std::size_t a_stride,
                             const std::int32_t* a_index, const float* b, std::size_t b_stride,
                             const std::int32_t* b_index, float* out, std::size_t out_stride);
void f32_vadd__avx512f(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, float* y,
                       std::size_t y_stride);
void f32_u8_quant__avx512bw(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                            std::size_t x_stride, bool nonnegative, std::uint8_t* q, std::size_t q_stride,
                            float* row_scale);
void f32_vadd_u8_quant__avx512bw(std::size_t rows, std::size_t cols, std::size_t padded_cols, const float* x,
                                 std::size_t x_stride, float* y, std::size_t y_stride, std::uint8_t* q,
                                 std::size_t q_stride, float* row_scale);
void f32_bf16_cvt__avx512bf16(std::size_t rows, std::size_t cols, const float* x, std::size_t x_stride, bf16* out,
                              std::size_t out_stride);
#endif

}  // namespace pushgn::kernels
