// Runs one packed layer over a block of rows by tiling it into micro-kernel calls.
#pragma once

#include "exec/packed_model.hpp"

namespace pushgn::detail {

// Start values of a layer's sums (GemmEpilogue's init sources, per output row of the block).
struct StartRows {
  const float* rows = nullptr;  // null: start from 0
  std::size_t stride = 0;
  const std::int32_t* index = nullptr;  // start row of each output row; null: the same row
  const float* rows2 = nullptr;         // added to the first source; null: none
  std::size_t stride2 = 0;
  const std::int32_t* index2 = nullptr;
};

// c[rows x out] = layer(start + a W^T) with fp32 input, fp32 output, normalisation set `set`.
void dense_f32(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, const float* a,
               std::size_t a_stride, float* c, std::size_t c_stride, const StartRows& start = {});
// An int8 layer's quantised input: rows x layer.kc bytes (stride kc) and a scale per row.
struct QuantRows {
  std::uint8_t* q = nullptr;
  float* row_scale = nullptr;
};

// Quantises fp32 rows (rows x layer.in) per row for int8 layer `layer` into `dst`.
void quantise_input(const kernels::KernelTable& kt, const PackedDense& layer, std::size_t rows, const float* a,
                    std::size_t a_stride, QuantRows dst);
// The same as dense_f32 for an int8 layer whose input `in` is quantised already: int32 sums,
// fp32 output.
void dense_int8(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, QuantRows in,
                float* c, std::size_t c_stride, const StartRows& start = {});
// The same, with the output quantised for the int8 layer `next` into `dst`: each block of the
// kernel's rows goes through `block` (kernel MR x layer.out floats, small enough to stay in L1)
// and is quantised there, so the fp32 activation never reaches memory. Same bytes and scales
// as dense_int8 followed by quantise_input for `next`.
void dense_int8_requantised(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows,
                            QuantRows in, const PackedDense& next, QuantRows dst, float* block,
                            const StartRows& start = {});
// The same with bf16 input; c is bf16 when store_bf16, else fp32.
void dense_bf16(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows,
                const kernels::bf16* a, std::size_t a_stride, void* c, std::size_t c_stride, bool store_bf16,
                const StartRows& start = {});

}  // namespace pushgn::detail
