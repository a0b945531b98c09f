// Workspace sizing (see chunk_workspace.hpp).
#include "exec/chunk_workspace.hpp"

#include <algorithm>

namespace pushgn::detail {
namespace {

// Elements per row rounded to a 64-byte line.
std::size_t line(std::size_t elements, std::size_t element_size) {
  const std::size_t per_line = 64 / element_size;
  return (std::max<std::size_t>(elements, 1) + per_line - 1) / per_line * per_line;
}

int widest(const std::vector<PackedDense>& layers) {
  int w = 0;
  for (const PackedDense& l : layers) w = std::max(w, l.out);
  return w;
}

}  // namespace

void ChunkWorkspace::reserve(const PackedModel& m, const ChunkSize& size) {
  const std::size_t f = sizeof(float), h = sizeof(kernels::bf16);
  const int v = m.node_latent, el = m.edge_latent, u = m.global_latent;
  Strides& s = stride;
  s.edge_h = line(std::max({widest_hidden(m.encoder_edge), widest_hidden(m.decoder_edge), m.edge_first.out,
                            widest_hidden(m.edge_rest)}),
                  f);
  s.node_h = line(std::max({widest_hidden(m.encoder_node), widest_hidden(m.decoder_node), m.node_first.out,
                            widest_hidden(m.node_rest)}),
                  f);
  s.graph_h = line(widest_hidden(m.core_global), f);
  s.e = line(el, f);
  s.node_in = line(v + el, f);
  s.v_new = line(v, f);
  s.graph_in = line(u + v + el, f);
  s.u_new = line(u, f);
  s.pair_terms = line(m.edge_sr.out, f);
  s.u_terms = line(m.u_terms.out, f);
  s.e16 = line(el + 1, h);  // + 1: room for the pad element of an odd width
  s.node_in16 = line(v + el + 1, h);
  s.edge_h16 = line(std::max(m.edge_first.out, widest(m.edge_rest)) + 1, h);
  s.node_h16 = line(std::max(m.node_first.out, widest(m.node_rest)) + 1, h);
  s.graph_in16 = line(u + v + el + 1, h);
  s.graph_h16 = line(widest(m.core_global) + 1, h);

  const std::size_t n = static_cast<std::size_t>(size.nodes), k = static_cast<std::size_t>(size.edges),
                    g = static_cast<std::size_t>(size.graphs);
  node_x.reserve(n * static_cast<std::size_t>(m.node_inputs.width()));  // the schema's input rows
  edge_x.reserve(k * kEdgeFeatures);
  for (int i = 0; i < 2; ++i) {
    edge_h[i].reserve(k * s.edge_h);
    node_h[i].reserve(n * s.node_h);
    graph_h[i].reserve(g * s.graph_h);
    if (m.precision == Precision::bf16) {
      edge_h16[i].reserve(k * s.edge_h16);
      node_h16[i].reserve(n * s.node_h16);
      graph_h16[i].reserve(g * s.graph_h16);
    }
  }
  e.reserve(k * s.e);
  e_new.reserve(k * s.e);
  node_in.reserve(n * s.node_in);
  v_new.reserve(n * s.v_new);
  graph_in.reserve(g * s.graph_in);
  u_new.reserve(g * s.u_new);
  pair_terms.reserve(n * s.pair_terms);
  u_terms.reserve(g * s.u_terms);
  if (m.precision == Precision::bf16) {
    e16.reserve(k * s.e16);
    node_in16.reserve(n * s.node_in16);
    graph_in16.reserve(g * s.graph_in16);
  }
  if (m.precision == Precision::int8) {
    const std::size_t most = std::max({n, k, g});
    for (int i = 0; i < 2; ++i) {
      quant[i].reserve(most * m.int8_widest_kc);
      quant_scale[i].reserve(most);
    }
    // A requantised layer's output is the next int8 layer's input: at most int8_widest_kc wide.
    quant_block.reserve(static_cast<std::size_t>(m.kernels->u8s8_gemm_mr) * m.int8_widest_kc);
    if (m.edge_first.int8) {
      e8.reserve(k * m.edge_first.kc);
      e8_scale.reserve(k);
    }
  }
  sender.reserve(k);
  receiver.reserve(k);
  node_graph.reserve(n);
  receiver_offset.reserve(n + 1);
  receiver_edges.reserve(k);
  graph_offset.reserve(g + 1);
  fill.reserve(n);
  if (m.mean_receivers || m.mean_graph) {
    in_degree.reserve(n);
    graph_nodes.reserve(g);
    graph_edges.reserve(g);
  }
}

}  // namespace pushgn::detail
