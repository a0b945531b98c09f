// The model packed once for one kernel table: weights in the micro-kernels' panel layout,
// per-set scale/shift padded to the tile width, and the first core layers split by input block
// so that per-node and per-graph terms are computed once per node and graph, not per edge.
// Immutable after construction; threads share it read-only.
#pragma once

#include <vector>

#include "exec/aligned_buffer.hpp"
#include "pushgn/kernels/table.hpp"
#include "pushgn/model.hpp"
#include "pushgn/node_inputs.hpp"

namespace pushgn::detail {

// One linear layer ready for a micro-kernel: c = act(scale[set] * (init + a W^T) + shift[set]).
struct PackedDense {
  int in = 0, out = 0, sets = 1;
  std::size_t kc = 0, np = 0;  // K rounded to KPACK, N rounded to NR
  bool relu = false;
  bool bf16 = false;   // packed for the bf16 kernel (weights in w16)
  bool int8 = false;   // packed for the int8 kernel (w8, wscale, zero_sum), else fp32 (w32)
  bool affine = true;  // false: no scale/shift (plain product, for split layers)
  // int8: the input follows a ReLU (quantised with zero point 0, else 128).
  bool nonnegative_input = false;
  AlignedBuffer<float> w32;
  AlignedBuffer<kernels::bf16> w16;
  AlignedBuffer<std::int8_t> w8;
  AlignedBuffer<float> wscale;           // [np] int8: the weight scale per output channel
  AlignedBuffer<std::int32_t> zero_sum;  // [np] int8: -zero point x sum of the channel's weights
  AlignedBuffer<float> scale, shift;     // [sets x np]

  const float* scale_of(int set) const { return affine ? scale.data() + static_cast<std::size_t>(set) * np : nullptr; }
  const float* shift_of(int set) const { return affine ? shift.data() + static_cast<std::size_t>(set) * np : nullptr; }
};

struct PackedModel {
  const kernels::KernelTable* kernels = nullptr;
  Precision precision = Precision::fp32;  // bf16: the core layers run so; int8: those and the
                                          // encoders' and decoders' inner layers (make_outer_layers)

  int node_latent = 0, edge_latent = 0, global_latent = 0, steps = 0;
  bool residual = true, delta = true;
  bool mean_receivers = false, mean_graph = false;  // pooled sums divided by their counts (pools_mean)

  std::vector<PackedDense> encoder_node, encoder_edge, decoder_node, decoder_edge;  // fp32 but under int8
  std::vector<PackedDense> core_global;
  // Core edge MLP: layer 0 split as W_e e + [W_s; W_r] v + W_u u, then layers 1...
  PackedDense edge_first;  // W_e, with layer 0's scale/shift/ReLU
  PackedDense edge_sr;     // [W_s; W_r] stacked: 2 x hidden outputs per node, plain product
  std::vector<PackedDense> edge_rest;
  // Core node MLP: layer 0 split as W_va [v, agg] + W_u u, then layers 1...
  PackedDense node_first;  // W_va, with layer 0's scale/shift/ReLU
  std::vector<PackedDense> node_rest;
  // The W_u blocks of both first layers stacked (edge layer's outputs first): one plain product
  // per graph.
  PackedDense u_terms;

  // The node input rows' column groups (docs/model.md, "Node inputs").
  NodeInputSchema node_inputs;
  // Input normalisation and output denormalisation (applied by plain loops: 15 and 3 columns).
  std::vector<float> node_in_mean, node_in_std, edge_in_mean, edge_in_std;
  std::vector<float> node_out_mean, node_out_std, edge_out_mean, edge_out_std;

  // Packs `params` for `table`; Precision::bf16 / int8 put the core layers in bf16 / int8. bf16
  // keeps the encoders and decoders fp32; int8 also runs their inner layers in int8, all but an
  // encoder's first layer (raw inputs) and a decoder's last (the outputs): make_outer_layers.
  PackedModel(const ModelParams& params, const kernels::KernelTable& table, Precision precision);

  // int8: the widest packed input (kc) of an int8 layer, which sizes the quantised-row buffers.
  std::size_t int8_widest_kc = 0;
};

// Widest output of any layer in `layers` except the last (0 if it has one layer).
int widest_hidden(const std::vector<PackedDense>& layers);

}  // namespace pushgn::detail
