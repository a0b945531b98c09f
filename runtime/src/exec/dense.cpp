// Row tiling of packed layers over the micro-kernels.
#include "exec/dense.hpp"

namespace pushgn::detail {

void dense_f32(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, const float* a,
               std::size_t a_stride, float* c, std::size_t c_stride, const float* init, std::size_t init_stride) {
  kernels::GemmEpilogue ep;
  ep.scale = layer.scale_of(set);
  ep.shift = layer.shift_of(set);
  ep.relu = layer.relu;
  ep.init_stride = init_stride;
  const std::size_t mr = static_cast<std::size_t>(kt.f32_gemm_mr);
  for (std::size_t m = 0; m < rows; m += mr) {
    ep.init = init != nullptr ? init + m * init_stride : nullptr;
    kt.f32_gemm(rows - m < mr ? rows - m : mr, layer.out, layer.kc, a + m * a_stride, a_stride, layer.w32.data(),
                c + m * c_stride, c_stride, ep);
  }
}

void dense_bf16(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows,
                const kernels::bf16* a, std::size_t a_stride, void* c, std::size_t c_stride, bool store_bf16,
                const float* init, std::size_t init_stride) {
  kernels::GemmEpilogue ep;
  ep.scale = layer.scale_of(set);
  ep.shift = layer.shift_of(set);
  ep.relu = layer.relu;
  ep.store_bf16 = store_bf16;
  ep.init_stride = init_stride;
  const std::size_t mr = static_cast<std::size_t>(kt.bf16_gemm_mr);
  const std::size_t element = store_bf16 ? sizeof(kernels::bf16) : sizeof(float);
  for (std::size_t m = 0; m < rows; m += mr) {
    ep.init = init != nullptr ? init + m * init_stride : nullptr;
    kt.bf16_gemm(rows - m < mr ? rows - m : mr, layer.out, layer.kc, a + m * a_stride, a_stride, layer.w16.data(),
                 static_cast<char*>(c) + m * c_stride * element, c_stride, ep);
  }
}

}  // namespace pushgn::detail
