// One thread's buffers for running a chunk: every activation of the forward pass, sized once
// for the largest chunk and reused, so a steady-state call allocates nothing. Rows are padded to
// whole cache lines; padding stays zero (the bf16 kernels read a row's pad element).
#pragma once

#include <cstdint>

#include "exec/aligned_buffer.hpp"
#include "exec/batch_plan.hpp"
#include "exec/packed_model.hpp"

namespace pushgn::detail {

struct ChunkWorkspace {
  // Row strides in elements, one per buffer below (the *_h buffers share theirs).
  struct Strides {
    std::size_t edge_h = 0, node_h = 0, graph_h = 0;
    std::size_t e = 0, node_in = 0, v_new = 0, graph_in = 0, u_new = 0;
    std::size_t pair_terms = 0, u_terms = 0;
    std::size_t e16 = 0, node_in16 = 0, graph_in16 = 0, edge_h16 = 0, node_h16 = 0, graph_h16 = 0;
  } stride;

  AlignedBuffer<float> node_x, edge_x;  // normalised inputs [nodes x node_in], [edges x 3]
  AlignedBuffer<float> edge_h[2], node_h[2], graph_h[2];
  AlignedBuffer<float> e, e_new;  // edge latents and this step's update
  AlignedBuffer<float> node_in;   // [v | sum of incoming e'] per node
  AlignedBuffer<float> v_new;
  AlignedBuffer<float> graph_in;  // [u | sum v' | sum e'] per graph
  AlignedBuffer<float> u_new;
  AlignedBuffer<float> pair_terms;  // per node: [W_s v | W_r v + W_u u]
  AlignedBuffer<float> u_terms;     // per graph: [W_u u of the edge layer | of the node layer]
  AlignedBuffer<kernels::bf16> e16, node_in16, graph_in16, edge_h16[2], node_h16[2], graph_h16[2];
  AlignedBuffer<std::uint8_t> quant[2];  // int8: a layer's quantised input rows (rows x its kc), and
  AlignedBuffer<float> quant_scale[2];   // the next one's when both are int8; their scales per row
  AlignedBuffer<float> quant_block;      // int8: one kernel block of a layer's fp32 output (MR rows)
  AlignedBuffer<std::uint8_t> e8;        // int8: the edge latents quantised for the first core edge
  AlignedBuffer<float> e8_scale;         // layer (edges x its kc), written with each residual update

  AlignedBuffer<std::int32_t> sender, receiver, node_graph;  // chunk-local indices
  AlignedBuffer<std::int32_t> receiver_offset;               // [nodes + 1] incoming edges per node
  AlignedBuffer<std::int32_t> receiver_edges;                // edges sorted by receiver (unsorted input)
  AlignedBuffer<std::int32_t> graph_offset;                  // [graphs + 1] nodes per graph
  AlignedBuffer<std::int32_t> fill;                          // counting-sort cursor per node
  AlignedBuffer<float> in_degree;                            // mean aggregation: [nodes] incoming edges,
  AlignedBuffer<float> graph_nodes, graph_edges;             // [graphs] nodes and edges per graph

  // Grows the buffers to hold `size` for `model` (no-op when they already do).
  void reserve(const PackedModel& model, const ChunkSize& size);
};

}  // namespace pushgn::detail
