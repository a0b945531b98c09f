// Row tiling of packed layers over the micro-kernels.
#include "exec/dense.hpp"

namespace pushgn::detail {
namespace {

kernels::GemmEpilogue epilogue(const PackedDense& layer, int set, const StartRows& start) {
  kernels::GemmEpilogue ep;
  ep.scale = layer.scale_of(set);
  ep.shift = layer.shift_of(set);
  ep.relu = layer.relu;
  ep.init_stride = start.stride;
  ep.init2_stride = start.stride2;
  return ep;
}

// Points the epilogue's start sources at the block of rows beginning at row m.
void start_at(kernels::GemmEpilogue& ep, const StartRows& start, std::size_t m) {
  const auto at = [m](const float* rows, std::size_t stride, const std::int32_t* index, const float*& row,
                      const std::int32_t*& idx) {
    row = rows == nullptr ? nullptr : (index != nullptr ? rows : rows + m * stride);
    idx = index != nullptr ? index + m : nullptr;
  };
  at(start.rows, start.stride, start.index, ep.init, ep.init_index);
  at(start.rows2, start.stride2, start.index2, ep.init2, ep.init2_index);
}

}  // namespace

void dense_f32(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, const float* a,
               std::size_t a_stride, float* c, std::size_t c_stride, const StartRows& start) {
  kernels::GemmEpilogue ep = epilogue(layer, set, start);
  const std::size_t mr = static_cast<std::size_t>(kt.f32_gemm_mr);
  for (std::size_t m = 0; m < rows; m += mr) {
    start_at(ep, start, m);
    const std::size_t count = rows - m < mr ? rows - m : mr;
    (count == 1 ? kt.f32_gemm_one_row : kt.f32_gemm)(count, layer.out, layer.kc, a + m * a_stride, a_stride,
                                                     layer.w32.data(), c + m * c_stride, c_stride, ep);
  }
}

void quantise_input(const kernels::KernelTable& kt, const PackedDense& layer, std::size_t rows, const float* a,
                    std::size_t a_stride, QuantRows dst) {
  kt.f32_u8_quant(rows, static_cast<std::size_t>(layer.in), layer.kc, a, a_stride, layer.nonnegative_input, dst.q,
                  layer.kc, dst.row_scale);
}

namespace {

kernels::QuantEpilogue quant_epilogue(const PackedDense& layer) {
  kernels::QuantEpilogue q;
  q.dequant = layer.wscale.data();
  q.zero_sum = layer.nonnegative_input ? nullptr : layer.zero_sum.data();
  return q;
}

}  // namespace

void dense_int8(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, QuantRows in,
                float* c, std::size_t c_stride, const StartRows& start) {
  kernels::GemmEpilogue ep = epilogue(layer, set, start);
  kernels::QuantEpilogue q = quant_epilogue(layer);
  const std::size_t mr = static_cast<std::size_t>(kt.u8s8_gemm_mr);
  for (std::size_t m = 0; m < rows; m += mr) {
    start_at(ep, start, m);
    q.row_scale = in.row_scale + m;
    const std::size_t count = rows - m < mr ? rows - m : mr;
    kt.u8s8_gemm(count, layer.out, layer.kc, in.q + m * layer.kc, layer.kc, layer.w8.data(), c + m * c_stride, c_stride,
                 ep, q);
  }
}

void dense_int8_requantised(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows,
                            QuantRows in, const PackedDense& next, QuantRows dst, float* block,
                            const StartRows& start) {
  kernels::GemmEpilogue ep = epilogue(layer, set, start);
  kernels::QuantEpilogue q = quant_epilogue(layer);
  const std::size_t mr = static_cast<std::size_t>(kt.u8s8_gemm_mr);
  const std::size_t width = static_cast<std::size_t>(layer.out);
  for (std::size_t m = 0; m < rows; m += mr) {
    start_at(ep, start, m);
    q.row_scale = in.row_scale + m;
    const std::size_t count = rows - m < mr ? rows - m : mr;
    kt.u8s8_gemm(count, layer.out, layer.kc, in.q + m * layer.kc, layer.kc, layer.w8.data(), block, width, ep, q);
    quantise_input(kt, next, count, block, width, {dst.q + m * next.kc, dst.row_scale + m});
  }
}

void dense_bf16(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows,
                const kernels::bf16* a, std::size_t a_stride, void* c, std::size_t c_stride, bool store_bf16,
                const StartRows& start) {
  kernels::GemmEpilogue ep = epilogue(layer, set, start);
  ep.store_bf16 = store_bf16;
  const std::size_t mr = static_cast<std::size_t>(kt.bf16_gemm_mr);
  const std::size_t element = store_bf16 ? sizeof(kernels::bf16) : sizeof(float);
  for (std::size_t m = 0; m < rows; m += mr) {
    start_at(ep, start, m);
    const std::size_t count = rows - m < mr ? rows - m : mr;
    (count == 1 ? kt.bf16_gemm_one_row : kt.bf16_gemm)(count, layer.out, layer.kc, a + m * a_stride, a_stride,
                                                       layer.w16.data(), static_cast<char*>(c) + m * c_stride * element,
                                                       c_stride, ep);
  }
}

}  // namespace pushgn::detail
