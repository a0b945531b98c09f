// Packing the model for a kernel table (see packed_model.hpp).
#include "exec/packed_model.hpp"

#include <algorithm>

#include "pushgn/kernels/pack.hpp"
#include "pushgn/wiring.hpp"

namespace pushgn::detail {
namespace {

// Packs an [n x k] weight (row stride w_stride) with optional per-set scale/shift [sets x n] for
// the kernels of `precision`; `nonnegative_input`: an int8 layer's input follows a ReLU.
PackedDense make_dense(const kernels::KernelTable& kt, Precision precision, int n, int k, const float* w,
                       std::size_t w_stride, int sets, const float* scale, const float* shift, bool relu,
                       bool nonnegative_input = false) {
  PackedDense d;
  d.in = k;
  d.out = n;
  d.sets = sets;
  d.relu = relu;
  d.bf16 = precision == Precision::bf16;
  d.int8 = precision == Precision::int8;
  d.nonnegative_input = d.int8 && nonnegative_input;
  d.affine = scale != nullptr;
  const std::size_t nr =
      static_cast<std::size_t>(d.int8 ? kt.u8s8_gemm_nr : (d.bf16 ? kt.bf16_gemm_nr : kt.f32_gemm_nr));
  const std::size_t kpack = d.int8 ? 4 : (d.bf16 ? 2 : 1);
  d.kc = kernels::packed_k(k, kpack);
  d.np = kernels::packed_n(n, nr);
  const std::size_t size = kernels::packed_gemm_size(k, n, nr, kpack);
  if (d.int8) {
    d.w8.reserve(size);
    d.wscale.reserve(d.np);
    d.zero_sum.reserve(d.np);
    kernels::pack_s8_gemm(k, n, nr, w, w_stride, d.w8.data(), d.wscale.data(), d.zero_sum.data());
    const std::int32_t zero = d.nonnegative_input ? 0 : 128;
    for (std::size_t j = 0; j < d.np; ++j) d.zero_sum.data()[j] *= -zero;  // colsum -> -zero x colsum
  } else if (d.bf16) {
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
PackedDense make_layer(const kernels::KernelTable& kt, Precision precision, const LayerParams& p, bool relu,
                       bool nonnegative_input) {
  return make_dense(kt, precision, p.out, p.in, p.weight.data(), p.in, p.sets, p.scale.data(), p.shift.data(), relu,
                    nonnegative_input);
}

// Layers [first, size) of an MLP (every layer but the first reads its predecessor's ReLU).
std::vector<PackedDense> make_layers(const kernels::KernelTable& kt, Precision precision,
                                     const std::vector<LayerParams>& mlp, bool activate_final, std::size_t first) {
  std::vector<PackedDense> out;
  for (std::size_t l = first; l < mlp.size(); ++l)
    out.push_back(make_layer(kt, precision, mlp[l], l + 1 < mlp.size() || activate_final, l > 0));
  return out;
}

// An encoder or decoder under Precision::int8: the layers between the first and the last of the
// MLP (and the last of an encoder, which writes the latent) run in int8 too, since they are ~10 %
// of the model's multiply-adds; an encoder's first layer (reads 3-17 raw features, too few for
// per-row scales) and a decoder's last (writes the prediction) stay fp32. Every other precision
// keeps them fp32.
std::vector<PackedDense> make_outer_layers(const kernels::KernelTable& kt, Precision core,
                                           const std::vector<LayerParams>& mlp, bool activate_final, bool encoder) {
  std::vector<PackedDense> out;
  for (std::size_t l = 0; l < mlp.size(); ++l) {
    const bool int8 = core == Precision::int8 && (encoder ? l > 0 : l + 1 < mlp.size());
    out.push_back(
        make_layer(kt, int8 ? Precision::int8 : Precision::fp32, mlp[l], l + 1 < mlp.size() || activate_final, l > 0));
  }
  return out;
}

std::size_t widest_kc(const std::vector<PackedDense>& layers) {
  std::size_t w = 0;
  for (const PackedDense& l : layers) w = std::max(w, l.kc);
  return w;
}

}  // namespace

int widest_hidden(const std::vector<PackedDense>& layers) {
  int w = 0;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) w = std::max(w, layers[l].out);
  return w;
}

// The chunk forward pass (exec/forward_chunk.cpp) implements this wiring and no other: its first
// core layers are split by these blocks, the receiver sums are segmented sums and the graph's edge
// sum comes from them. A change to pushgn/wiring.hpp fails here until the fast path follows it.
constexpr bool same(InputBlockSpec a, LatentSet source, bool updated, BlockRoute route) {
  return a.source == source && a.updated == updated && a.route == route;
}
constexpr bool core_wiring_is_the_fast_paths() {
  const CoreUpdate &edge = kCoreUpdates[0], &node = kCoreUpdates[1], &global = kCoreUpdates[2];
  return edge.mlp == kCoreEdge && edge.output == LatentSet::edge && edge.block_count == 4 &&
         same(edge.blocks[0], LatentSet::edge, false, BlockRoute::own) &&
         same(edge.blocks[1], LatentSet::node, false, BlockRoute::sender) &&
         same(edge.blocks[2], LatentSet::node, false, BlockRoute::receiver) &&
         same(edge.blocks[3], LatentSet::global, false, BlockRoute::graph) && node.mlp == kCoreNode &&
         node.output == LatentSet::node && node.block_count == 3 &&
         same(node.blocks[0], LatentSet::node, false, BlockRoute::own) &&
         same(node.blocks[1], LatentSet::edge, true, BlockRoute::to_receiver) &&
         same(node.blocks[2], LatentSet::global, false, BlockRoute::graph) && global.mlp == kCoreGlobal &&
         global.output == LatentSet::global && global.block_count == 3 &&
         same(global.blocks[0], LatentSet::global, false, BlockRoute::own) &&
         same(global.blocks[1], LatentSet::node, true, BlockRoute::to_graph) &&
         same(global.blocks[2], LatentSet::edge, true, BlockRoute::to_graph);
}
static_assert(core_wiring_is_the_fast_paths(), "the fast path does not implement pushgn/wiring.hpp's wiring");

PackedModel::PackedModel(const ModelParams& p, const kernels::KernelTable& kt, Precision core_precision)
    : kernels(&kt), precision(core_precision) {
  const Precision core = precision;  // how the core layers are packed
  const Architecture& a = p.arch;
  node_latent = a.node_latent;
  edge_latent = a.edge_latent;
  global_latent = a.global_latent;
  steps = a.steps;
  residual = a.residual;
  mean_receivers = pools_mean(a.aggregation, false);
  mean_graph = pools_mean(a.aggregation, true);
  delta = a.output == OutputMode::delta;
  const auto final_relu = [&](MlpId id) { return a.mlps[id].activate_final; };

  encoder_node = make_outer_layers(kt, core, p.mlps[kEncoderNode], final_relu(kEncoderNode), true);
  encoder_edge = make_outer_layers(kt, core, p.mlps[kEncoderEdge], final_relu(kEncoderEdge), true);
  decoder_node = make_outer_layers(kt, core, p.mlps[kDecoderNode], final_relu(kDecoderNode), false);
  decoder_edge = make_outer_layers(kt, core, p.mlps[kDecoderEdge], final_relu(kDecoderEdge), false);
  core_global = make_layers(kt, core, p.mlps[kCoreGlobal], final_relu(kCoreGlobal), 0);

  const int v = node_latent, e = edge_latent, u = global_latent;
  // The split first layers follow the wiring's column blocks (pushgn/wiring.hpp): edge
  // [e, v_sender, v_receiver, u], node [v, aggregated e', u]; the kernels below are written for
  // exactly this wiring, which core_wiring_is_the_fast_paths checks.
  const LayerParams& edge0 = p.mlps[kCoreEdge][0];
  const LayerParams& node0 = p.mlps[kCoreNode][0];
  const CoreUpdate& edge_update = core_update(kCoreEdge);
  const CoreUpdate& node_update = core_update(kCoreNode);
  const int sender_col = block_column(a, edge_update, 1), receiver_col = block_column(a, edge_update, 2);
  const int edge_u_col = block_column(a, edge_update, 3), node_u_col = block_column(a, node_update, 2);
  const int h = edge0.out, hn = node0.out;
  const bool edge_relu = p.mlps[kCoreEdge].size() > 1 || final_relu(kCoreEdge);
  const bool node_relu = p.mlps[kCoreNode].size() > 1 || final_relu(kCoreNode);

  edge_first = make_dense(kt, core, h, e, edge0.weight.data(), edge0.in, edge0.sets, edge0.scale.data(),
                          edge0.shift.data(), edge_relu);
  std::vector<float> sr(static_cast<std::size_t>(2 * h) * v);
  for (int j = 0; j < h; ++j) {
    std::copy_n(&edge0.weight[j * edge0.in + sender_col], v, &sr[j * v]);
    std::copy_n(&edge0.weight[j * edge0.in + receiver_col], v, &sr[(h + j) * v]);
  }
  edge_sr = make_dense(kt, core, 2 * h, v, sr.data(), v, 1, nullptr, nullptr, false);
  edge_rest = make_layers(kt, core, p.mlps[kCoreEdge], final_relu(kCoreEdge), 1);

  node_first = make_dense(kt, core, hn, v + e, node0.weight.data(), node0.in, node0.sets, node0.scale.data(),
                          node0.shift.data(), node_relu);
  node_rest = make_layers(kt, core, p.mlps[kCoreNode], final_relu(kCoreNode), 1);

  std::vector<float> wu(static_cast<std::size_t>(h + hn) * u);
  for (int j = 0; j < h; ++j) std::copy_n(&edge0.weight[j * edge0.in + edge_u_col], u, &wu[j * u]);
  for (int j = 0; j < hn; ++j) std::copy_n(&node0.weight[j * node0.in + node_u_col], u, &wu[(h + j) * u]);
  u_terms = make_dense(kt, core, h + hn, u, wu.data(), u, 1, nullptr, nullptr, false);

  if (precision == Precision::int8) {
    int8_widest_kc = std::max({widest_kc(core_global), edge_first.kc, edge_sr.kc, widest_kc(edge_rest), node_first.kc,
                               widest_kc(node_rest), u_terms.kc, widest_kc(encoder_node), widest_kc(encoder_edge),
                               widest_kc(decoder_node), widest_kc(decoder_edge)});
  }

  node_inputs = node_input_schema(p.arch);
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
