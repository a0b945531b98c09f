// Packing the model for a kernel table (see packed_model.hpp).
#include "exec/packed_model.hpp"

#include <algorithm>

#include "pushgn/kernels/pack.hpp"

namespace pushgn::detail {
namespace {

// Packs an [n x k] weight (row stride w_stride) with optional per-set scale/shift [sets x n].
PackedDense make_dense(const kernels::KernelTable& kt, bool bf16, int n, int k, const float* w, std::size_t w_stride,
                       int sets, const float* scale, const float* shift, bool relu) {
  PackedDense d;
  d.in = k;
  d.out = n;
  d.sets = sets;
  d.relu = relu;
  d.bf16 = bf16;
  d.affine = scale != nullptr;
  const std::size_t nr = static_cast<std::size_t>(bf16 ? kt.bf16_gemm_nr : kt.f32_gemm_nr);
  const std::size_t kpack = bf16 ? 2 : 1;
  d.kc = kernels::packed_k(k, kpack);
  d.np = kernels::packed_n(n, nr);
  const std::size_t size = kernels::packed_gemm_size(k, n, nr, kpack);
  if (bf16) {
    d.w16.reserve(size);
    kernels::pack_bf16_gemm(k, n, nr, w, w_stride, d.w16.data());
  } else {
    d.w32.reserve(size);
    kernels::pack_f32_gemm(k, n, nr, w, w_stride, d.w32.data());
  }
  if (d.affine) {
    d.scale.reserve(sets * d.np);
    d.shift.reserve(sets * d.np);
    for (int s = 0; s < sets; ++s) {
      std::copy_n(scale + s * n, n, d.scale.data() + s * d.np);
      std::copy_n(shift + s * n, n, d.shift.data() + s * d.np);
    }
  }
  return d;
}

// A whole layer: y = act(scale[s] * (W x) + shift[s]).
PackedDense make_layer(const kernels::KernelTable& kt, bool bf16, const LayerParams& p, bool relu) {
  return make_dense(kt, bf16, p.out, p.in, p.weight.data(), p.in, p.sets, p.scale.data(), p.shift.data(), relu);
}

// Layers [first, size) of an MLP.
std::vector<PackedDense> make_layers(const kernels::KernelTable& kt, bool bf16, const std::vector<LayerParams>& mlp,
                                     bool activate_final, std::size_t first) {
  std::vector<PackedDense> out;
  for (std::size_t l = first; l < mlp.size(); ++l)
    out.push_back(make_layer(kt, bf16, mlp[l], l + 1 < mlp.size() || activate_final));
  return out;
}

}  // namespace

int widest_hidden(const std::vector<PackedDense>& layers) {
  int w = 0;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) w = std::max(w, layers[l].out);
  return w;
}

PackedModel::PackedModel(const ModelParams& p, const kernels::KernelTable& kt, Precision core_precision)
    : kernels(&kt), precision(core_precision) {
  const bool bf16 = precision == Precision::bf16;  // how the core layers are packed
  const Architecture& a = p.arch;
  node_latent = a.node_latent;
  edge_latent = a.edge_latent;
  global_latent = a.global_latent;
  steps = a.steps;
  residual = a.residual;
  delta = a.output == OutputMode::delta;
  const auto final_relu = [&](MlpId id) { return a.mlps[id].activate_final; };

  encoder_node = make_layers(kt, false, p.mlps[kEncoderNode], final_relu(kEncoderNode), 0);
  encoder_edge = make_layers(kt, false, p.mlps[kEncoderEdge], final_relu(kEncoderEdge), 0);
  decoder_node = make_layers(kt, false, p.mlps[kDecoderNode], final_relu(kDecoderNode), 0);
  decoder_edge = make_layers(kt, false, p.mlps[kDecoderEdge], final_relu(kDecoderEdge), 0);
  core_global = make_layers(kt, bf16, p.mlps[kCoreGlobal], final_relu(kCoreGlobal), 0);

  const int v = node_latent, e = edge_latent, u = global_latent;
  const LayerParams& edge0 = p.mlps[kCoreEdge][0];  // inputs [e, v_sender, v_receiver, u]
  const LayerParams& node0 = p.mlps[kCoreNode][0];  // inputs [v, aggregated e', u]
  const int h = edge0.out, hn = node0.out;
  const bool edge_relu = p.mlps[kCoreEdge].size() > 1 || final_relu(kCoreEdge);
  const bool node_relu = p.mlps[kCoreNode].size() > 1 || final_relu(kCoreNode);

  edge_first = make_dense(kt, bf16, h, e, edge0.weight.data(), edge0.in, edge0.sets, edge0.scale.data(),
                          edge0.shift.data(), edge_relu);
  std::vector<float> sr(static_cast<std::size_t>(2 * h) * v);
  for (int j = 0; j < h; ++j) {
    std::copy_n(&edge0.weight[j * edge0.in + e], v, &sr[j * v]);
    std::copy_n(&edge0.weight[j * edge0.in + e + v], v, &sr[(h + j) * v]);
  }
  edge_sr = make_dense(kt, bf16, 2 * h, v, sr.data(), v, 1, nullptr, nullptr, false);
  edge_rest = make_layers(kt, bf16, p.mlps[kCoreEdge], final_relu(kCoreEdge), 1);

  node_first = make_dense(kt, bf16, hn, v + e, node0.weight.data(), node0.in, node0.sets, node0.scale.data(),
                          node0.shift.data(), node_relu);
  node_rest = make_layers(kt, bf16, p.mlps[kCoreNode], final_relu(kCoreNode), 1);

  std::vector<float> wu(static_cast<std::size_t>(h + hn) * u);
  for (int j = 0; j < h; ++j) std::copy_n(&edge0.weight[j * edge0.in + e + 2 * v], u, &wu[j * u]);
  for (int j = 0; j < hn; ++j) std::copy_n(&node0.weight[j * node0.in + v + e], u, &wu[(h + j) * u]);
  u_terms = make_dense(kt, bf16, h + hn, u, wu.data(), u, 1, nullptr, nullptr, false);

  node_in_mean = p.node_in.mean;
  node_in_std = p.node_in.std;
  edge_in_mean = p.edge_in.mean;
  edge_in_std = p.edge_in.std;
  node_out_mean = p.node_out.mean;
  node_out_std = p.node_out.std;
  edge_out_mean = p.edge_out.mean;
  edge_out_std = p.edge_out.std;
}

}  // namespace pushgn::detail
