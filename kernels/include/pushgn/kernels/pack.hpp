// Weight packing for the GEMM micro-kernels: done once at load, streamed by every call.
//
// Layout for a kernel with NR columns and KPACK (1 fp32, 2 bf16, 4 int8), K x N weights:
// panel p covers columns [p*NR, p*NR + NR); panel p starts at element p * NR * kc with
// kc = round_up(K, KPACK), and holds for each group of KPACK rows k, for each column j < NR,
// the KPACK values W[k..k+KPACK)[p*NR + j]. Columns >= N and rows >= K are zero.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pushgn/kernels/gemm.hpp"

namespace pushgn::kernels {

// K rounded up to the kernel's KPACK: the kc the kernel is called with.
std::size_t packed_k(std::size_t k, std::size_t kpack);
// N rounded up to NR: the length scale and shift arrays need.
std::size_t packed_n(std::size_t n, std::size_t nr);
// Elements of the packed weights.
std::size_t packed_gemm_size(std::size_t k, std::size_t n, std::size_t nr, std::size_t kpack);
// Packs an [n x k] matrix (a layer's weight [out x in]; element (j, i) at w[j * w_stride + i])
// for a fp32 kernel with NR = nr; `packed` holds packed_gemm_size(k, n, nr, 1) floats.
void pack_f32_gemm(std::size_t k, std::size_t n, std::size_t nr, const float* w, std::size_t w_stride, float* packed);
// Packs a [k x n] matrix stored by rows (element (i, j) at b[i * b_stride + j]: the right-hand
// operand of a product as it lies in memory, e.g. activations in the weight gradient X^T dY) for a
// fp32 kernel with NR = nr; the same layout as pack_f32_gemm of its transpose.
void pack_f32_gemm_rows(std::size_t k, std::size_t n, std::size_t nr, const float* b, std::size_t b_stride,
                        float* packed);
// As pack_f32_gemm, rounding to bf16, for a bf16 kernel (KPACK = 2).
void pack_bf16_gemm(std::size_t k, std::size_t n, std::size_t nr, const float* w, std::size_t w_stride, bf16* packed);

// Quantises an [n x k] matrix (a layer's weight [out x in], as pack_f32_gemm reads it) per output
// channel to int8 and packs it for an int8 kernel with NR = nr (KPACK = 4): symmetric,
// scale[j] = max_i |w[j][i]| / 127 (1 for an all-zero row), q = round(w / scale) in [-127, 127].
// Writes scale[j] and colsum[j] = sum_i q[j][i] for j < packed_n(n, nr) (zero beyond n); `packed`
// holds packed_gemm_size(k, n, nr, 4) bytes. Throws nothing; non-finite weights are the caller's
// to reject (the weight file's reader does).
void pack_s8_gemm(std::size_t k, std::size_t n, std::size_t nr, const float* w, std::size_t w_stride,
                  std::int8_t* packed, float* scale, std::int32_t* colsum);

// fp32 to bf16, round to nearest even (NaN stays NaN).
bf16 bf16_from_f32(float x);
// bf16 to fp32 (exact).
float f32_from_bf16(bf16 x);

}  // namespace pushgn::kernels
