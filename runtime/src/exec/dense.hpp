// Runs one packed layer over a block of rows by tiling it into micro-kernel calls.
#pragma once

#include "exec/packed_model.hpp"

namespace pushgn::detail {

// c[rows x out] = layer(init + a W^T) with fp32 input, fp32 output, normalisation set `set`.
void dense_f32(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, const float* a,
               std::size_t a_stride, float* c, std::size_t c_stride, const float* init = nullptr,
               std::size_t init_stride = 0);
// The same with bf16 input; c is bf16 when store_bf16, else fp32.
void dense_bf16(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows,
                const kernels::bf16* a, std::size_t a_stride, void* c, std::size_t c_stride, bool store_bf16,
                const float* init = nullptr, std::size_t init_stride = 0);

}  // namespace pushgn::detail
