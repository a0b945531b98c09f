// The chunk forward pass. The first core layers never build the concatenated inputs:
//   edge layer 0:  W [e, v_s, v_r, u] = W_e e + (W_s v)[s] + (W_r v + W_u u)[r],
//   node layer 0:  W [v, agg, u]      = W_va [v, agg] + (W_u u)[graph],
// with W_s v, W_r v once per node and W_u u once per graph; the per-edge and per-node sums enter
// the micro-kernel as its initial accumulator. Receiver sums are segmented sums over the
// receiver-major edge order (or over a receiver index for other orders), and the per-graph edge
// sum is the sum of the receiver sums. Mean aggregation divides each sum by its count once it
// is formed (the graph's edge sum is taken from the receiver sums before they are divided).
#include "exec/forward_chunk.hpp"

#include <span>

#include "exec/dense.hpp"

namespace pushgn::detail {
namespace {

// A block of activations: fp32 or bf16 rows.
struct Rows {
  void* data;
  std::size_t stride;
  bool bf16;
};

Rows f32(float* p, std::size_t stride) { return {p, stride, false}; }
Rows b16(kernels::bf16* p, std::size_t stride) { return {p, stride, true}; }

// An int8 layer's scratch: two quantised-row buffers (a layer's input and, when the next layer
// is int8 too, its output) and the block buffer of dense_int8_requantised.
struct Int8Scratch {
  QuantRows rows[2];
  float* block = nullptr;
};

void apply(const kernels::KernelTable& kt, const PackedDense& layer, int set, std::size_t rows, Rows in, Rows out,
           const Int8Scratch& scratch, const StartRows& start = {}) {
  if (layer.int8) {  // fp32 in and out (as the fp32 path), quantised inside
    quantise_input(kt, layer, rows, static_cast<const float*>(in.data), in.stride, scratch.rows[0]);
    dense_int8(kt, layer, set, rows, scratch.rows[0], static_cast<float*>(out.data), out.stride, start);
  } else if (layer.bf16) {
    dense_bf16(kt, layer, set, rows, static_cast<const kernels::bf16*>(in.data), in.stride, out.data, out.stride,
               out.bf16, start);
  } else {
    dense_f32(kt, layer, set, rows, static_cast<const float*>(in.data), in.stride, static_cast<float*>(out.data),
              out.stride, start);
  }
}

// Runs `first` (if given, from `start`) and then `rest` over `rows`; hidden activations
// alternate between hidden[0] and hidden[1], the last layer writes `out`. Between two int8
// layers the activation passes quantised (scratch.rows[0] and [1] in turn), never as fp32.
// `in_quantised`, when given, is `in` quantised for the first layer already (an int8 layer).
void chain(const kernels::KernelTable& kt, int set, std::size_t rows, const PackedDense* first,
           std::span<const PackedDense> rest, Rows in, const StartRows& start, const Rows hidden[2], Rows out,
           const Int8Scratch& scratch, const QuantRows* in_quantised = nullptr) {
  const std::size_t count = rest.size() + (first != nullptr ? 1 : 0);
  const auto layer_at = [&](std::size_t i) -> const PackedDense& {
    return first != nullptr ? (i == 0 ? *first : rest[i - 1]) : rest[i];
  };
  Rows cur = in;
  const QuantRows* quantised = in_quantised;  // this layer's input, if it is quantised already
  int written = 1;                            // the scratch.rows a requantised layer wrote last
  for (std::size_t i = 0; i < count; ++i) {
    const PackedDense& layer = layer_at(i);
    const StartRows& from = i == 0 ? start : StartRows{};
    const PackedDense* next = i + 1 < count ? &layer_at(i + 1) : nullptr;
    if (!layer.int8) {
      const Rows dst = next == nullptr ? out : hidden[i % 2];
      apply(kt, layer, set, rows, cur, dst, scratch, from);
      cur = dst;
      continue;
    }
    if (quantised == nullptr) {
      written = 0;
      quantise_input(kt, layer, rows, static_cast<const float*>(cur.data), cur.stride, scratch.rows[0]);
      quantised = &scratch.rows[0];
    }
    if (next != nullptr && next->int8) {
      written = 1 - written;
      dense_int8_requantised(kt, layer, set, rows, *quantised, *next, scratch.rows[written], scratch.block, from);
      quantised = &scratch.rows[written];
    } else {
      const Rows dst = next == nullptr ? out : hidden[i % 2];
      dense_int8(kt, layer, set, rows, *quantised, static_cast<float*>(dst.data), dst.stride, from);
      quantised = nullptr;
      cur = dst;
    }
  }
}

// Normalised input features: (x - mean) / std.
void normalise(const float* raw, std::size_t rows, const std::vector<float>& mean, const std::vector<float>& std,
               float* out) {
  const std::size_t cols = mean.size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < cols; ++c) out[i * cols + c] = (raw[i * cols + c] - mean[c]) / std[c];
  }
}

// Normalised node inputs (docs/model.md, "Node inputs"): the schema's raw rows, normalised in place;
// node_graph is chunk-local, pushers start at the chunk's first graph.
void normalise_nodes(const NodeInputSchema& schema, const NodeInputSources& sources, std::size_t rows,
                     const std::vector<float>& mean, const std::vector<float>& std, float* out) {
  write_node_inputs(schema, sources, rows, out);
  const std::size_t cols = mean.size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < cols; ++c) out[i * cols + c] = (out[i * cols + c] - mean[c]) / std[c];
  }
}

// Decoder output to features: y * std + mean, plus the raw input in delta mode.
void finish(float* y, std::size_t rows, const std::vector<float>& mean, const std::vector<float>& std, const float* raw,
            bool delta) {
  const std::size_t cols = mean.size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < cols; ++c) {
      float& x = y[i * cols + c];
      x = x * std[c] + mean[c];
      if (delta) x += raw[i * cols + c];
    }
  }
}

class ChunkForward {
 public:
  ChunkForward(const PackedModel& m, const GraphBatch& b, const Chunk& c, ChunkWorkspace& ws)
      : m_(m), kt_(*m.kernels), b_(b), ws_(ws), s_(ws.stride) {
    g0_ = c.first;
    graphs_ = static_cast<std::size_t>(c.last - c.first);
    n0_ = b.node_offset[c.first];
    k0_ = b.edge_offset[c.first];
    nodes_ = static_cast<std::size_t>(b.node_offset[c.last] - n0_);
    edges_ = static_cast<std::size_t>(b.edge_offset[c.last] - k0_);
    // int8: the edge latents are quantised for the first core edge layer where they are written
    // (the encoder's output, then each residual update), not re-read for it at every step.
    e8_ = m.edge_first.int8 && !m.edge_first.nonnegative_input && m.residual && m.edge_first.in == m.edge_latent;
  }

  void run(GraphPrediction& out, bool edges) {
    index();
    encode();
    for (int step = 0; step < m_.steps; ++step) process(step);
    decode(out, edges);
  }

 private:
  // Chunk-local sender, receiver and graph indices; incoming-edge segments per node.
  void index() {
    std::int32_t* graph_offset = ws_.graph_offset.data();
    std::int32_t* node_graph = ws_.node_graph.data();
    for (std::size_t g = 0; g <= graphs_; ++g) graph_offset[g] = b_.node_offset[g0_ + g] - n0_;
    for (std::size_t g = 0; g < graphs_; ++g) {
      for (std::int32_t i = graph_offset[g]; i < graph_offset[g + 1]; ++i) node_graph[i] = static_cast<std::int32_t>(g);
    }
    std::int32_t* sender = ws_.sender.data();
    std::int32_t* receiver = ws_.receiver.data();
    std::int32_t* offset = ws_.receiver_offset.data();
    bool sorted = true;
    for (std::size_t i = 0; i <= nodes_; ++i) offset[i] = 0;
    for (std::size_t k = 0; k < edges_; ++k) {
      sender[k] = b_.senders[k0_ + k] - n0_;
      receiver[k] = b_.receivers[k0_ + k] - n0_;
      ++offset[receiver[k] + 1];
      if (k > 0 && receiver[k] < receiver[k - 1]) sorted = false;
    }
    for (std::size_t i = 0; i < nodes_; ++i) offset[i + 1] += offset[i];
    receiver_edges_ = nullptr;
    if (!sorted) {  // stable counting sort: each receiver's edges stay in ascending order
      std::int32_t* fill = ws_.fill.data();
      std::int32_t* order = ws_.receiver_edges.data();
      for (std::size_t i = 0; i < nodes_; ++i) fill[i] = offset[i];
      for (std::size_t k = 0; k < edges_; ++k) order[fill[receiver[k]]++] = static_cast<std::int32_t>(k);
      receiver_edges_ = order;
    }
    if (m_.mean_receivers || m_.mean_graph) {
      float* in_degree = ws_.in_degree.data();
      float* graph_nodes = ws_.graph_nodes.data();
      float* graph_edges = ws_.graph_edges.data();
      for (std::size_t i = 0; i < nodes_; ++i) in_degree[i] = static_cast<float>(offset[i + 1] - offset[i]);
      for (std::size_t g = 0; g < graphs_; ++g) {
        graph_nodes[g] = static_cast<float>(graph_offset[g + 1] - graph_offset[g]);
        graph_edges[g] = static_cast<float>(b_.edge_offset[g0_ + g + 1] - b_.edge_offset[g0_ + g]);
      }
    }
  }

  // Mean aggregation: rows[r][0..cols) /= count[r] where count[r] > 0 (a zero count pooled nothing).
  static void divide_rows(std::size_t rows, int cols, const float* count, float* x, std::size_t stride) {
    for (std::size_t r = 0; r < rows; ++r) {
      if (count[r] <= 0) continue;
      float* row = x + r * stride;
      for (int c = 0; c < cols; ++c) row[c] /= count[r];
    }
  }

  void encode() {
    const auto rows_from = [](const std::vector<float>& v, std::size_t first, int width) {
      return v.empty() ? nullptr : v.data() + first * std::size_t(width);
    };
    normalise_nodes(m_.node_inputs,
                    {b_.nodes.data() + n0_ * kNodeFeatures, rows_from(b_.pushers, std::size_t(g0_), kPusherFeatures),
                     ws_.node_graph.data(), rows_from(b_.shapes, std::size_t(n0_), kShapeFeatures),
                     rows_from(b_.materials, std::size_t(n0_), kMaterialFeatures)},
                    nodes_, m_.node_in_mean, m_.node_in_std, ws_.node_x.data());
    normalise(b_.edges.data() + k0_ * kEdgeFeatures, edges_, m_.edge_in_mean, m_.edge_in_std, ws_.edge_x.data());
    const Rows node_hidden[2] = {f32(ws_.node_h[0].data(), s_.node_h), f32(ws_.node_h[1].data(), s_.node_h)};
    const Rows edge_hidden[2] = {f32(ws_.edge_h[0].data(), s_.edge_h), f32(ws_.edge_h[1].data(), s_.edge_h)};
    chain(kt_, 0, nodes_, nullptr, m_.encoder_node, f32(ws_.node_x.data(), m_.node_in_mean.size()), {}, node_hidden,
          f32(ws_.node_in.data(), s_.node_in), quant());
    chain(kt_, 0, edges_, nullptr, m_.encoder_edge, f32(ws_.edge_x.data(), kEdgeFeatures), {}, edge_hidden,
          f32(ws_.e.data(), s_.e), quant());
    if (e8_) quantise_input(kt_, m_.edge_first, edges_, ws_.e.data(), s_.e, edge_quantised());
    ws_.graph_in.zero(graphs_ * s_.graph_in);  // u = 0
    if (m_.precision == Precision::bf16) {
      ws_.graph_in16.zero(graphs_ * s_.graph_in16);
      kt_.f32_bf16_cvt(nodes_, m_.node_latent, ws_.node_in.data(), s_.node_in, ws_.node_in16.data(), s_.node_in16);
      kt_.f32_bf16_cvt(edges_, m_.edge_latent, ws_.e.data(), s_.e, ws_.e16.data(), s_.e16);
    }
  }

  void process(int step) {
    const int v = m_.node_latent, e = m_.edge_latent, u = m_.global_latent;
    const bool bf16 = m_.precision == Precision::bf16;
    const std::size_t h = static_cast<std::size_t>(m_.edge_first.out);
    float* node_in = ws_.node_in.data();
    float* graph_in = ws_.graph_in.data();
    float* pair = ws_.pair_terms.data();
    float* u_terms = ws_.u_terms.data();

    // Per-node and per-graph terms of the first edge and node layers; the receiver's and the
    // graph's edge terms combined per node: pair = [W_s v | W_r v + (W_u u)[graph]].
    const Rows v_rows = bf16 ? b16(ws_.node_in16.data(), s_.node_in16) : f32(node_in, s_.node_in);
    apply(kt_, m_.edge_sr, 0, nodes_, v_rows, f32(pair, s_.pair_terms), quant());
    const Rows u_rows = bf16 ? b16(ws_.graph_in16.data(), s_.graph_in16) : f32(graph_in, s_.graph_in);
    apply(kt_, m_.u_terms, 0, graphs_, u_rows, f32(u_terms, s_.u_terms), quant());
    kt_.f32_gather_add(nodes_, h, pair + h, s_.pair_terms, nullptr, u_terms, s_.u_terms, ws_.node_graph.data(),
                       pair + h, s_.pair_terms);

    // Edge MLP: layer 0 starts from pair[sender][W_s v] + pair[receiver][W_r v + W_u u].
    const StartRows edge_start{pair, s_.pair_terms, ws_.sender.data(), pair + h, s_.pair_terms, ws_.receiver.data()};
    const Rows e_rows = bf16 ? b16(ws_.e16.data(), s_.e16) : f32(ws_.e.data(), s_.e);
    const Rows edge_hidden[2] = {
        bf16 ? b16(ws_.edge_h16[0].data(), s_.edge_h16) : f32(ws_.edge_h[0].data(), s_.edge_h),
        bf16 ? b16(ws_.edge_h16[1].data(), s_.edge_h16) : f32(ws_.edge_h[1].data(), s_.edge_h)};
    float* e_new = ws_.e_new.data();
    const QuantRows e8 = edge_quantised();
    chain(kt_, step, edges_, &m_.edge_first, m_.edge_rest, e_rows, edge_start, edge_hidden, f32(e_new, s_.e), quant(),
          e8_ ? &e8 : nullptr);

    // Incoming sums per node, next to v in node_in, and the graph's edge sum from them (sum e'
    // over the graph = sum of its nodes' incoming sums); then the edge residual (quantised for the
    // next step's first edge layer as it is written, except after the last: the decoder reads fp32).
    const std::int32_t* graph_offset = ws_.graph_offset.data();
    kt_.f32_segsum(nodes_, e, e_new, s_.e, ws_.receiver_offset.data(), receiver_edges_, node_in + v, s_.node_in);
    kt_.f32_segsum(graphs_, e, node_in + v, s_.node_in, graph_offset, nullptr, graph_in + u + v, s_.graph_in);
    if (m_.mean_receivers) divide_rows(nodes_, e, ws_.in_degree.data(), node_in + v, s_.node_in);
    if (m_.mean_graph) divide_rows(graphs_, e, ws_.graph_edges.data(), graph_in + u + v, s_.graph_in);
    if (e8_ && step + 1 < m_.steps) {
      kt_.f32_vadd_u8_quant(edges_, e, m_.edge_first.kc, e_new, s_.e, ws_.e.data(), s_.e, e8.q, m_.edge_first.kc,
                            e8.row_scale);
    } else {
      update(edges_, e, e_new, s_.e, ws_.e.data(), s_.e);
    }
    if (bf16) {
      kt_.f32_bf16_cvt(edges_, e, ws_.e.data(), s_.e, ws_.e16.data(), s_.e16);
      kt_.f32_bf16_cvt(nodes_, e, node_in + v, s_.node_in, ws_.node_in16.data() + v, s_.node_in16);
    }

    // Node MLP: layer 0 starts from (W_u u)[graph].
    const StartRows node_start{u_terms + h, s_.u_terms, ws_.node_graph.data()};
    const Rows node_rows = bf16 ? b16(ws_.node_in16.data(), s_.node_in16) : f32(node_in, s_.node_in);
    const Rows node_hidden[2] = {
        bf16 ? b16(ws_.node_h16[0].data(), s_.node_h16) : f32(ws_.node_h[0].data(), s_.node_h),
        bf16 ? b16(ws_.node_h16[1].data(), s_.node_h16) : f32(ws_.node_h[1].data(), s_.node_h)};
    float* v_new = ws_.v_new.data();
    chain(kt_, step, nodes_, &m_.node_first, m_.node_rest, node_rows, node_start, node_hidden, f32(v_new, s_.v_new),
          quant());

    // Global MLP on [u, sum v', sum e'] (or the means; the edge part was formed above).
    kt_.f32_segsum(graphs_, v, v_new, s_.v_new, graph_offset, nullptr, graph_in + u, s_.graph_in);
    if (m_.mean_graph) divide_rows(graphs_, v, ws_.graph_nodes.data(), graph_in + u, s_.graph_in);
    if (bf16) {
      kt_.f32_bf16_cvt(graphs_, v + e, graph_in + u, s_.graph_in, ws_.graph_in16.data() + u, s_.graph_in16);
    }
    const Rows graph_hidden[2] = {
        bf16 ? b16(ws_.graph_h16[0].data(), s_.graph_h16) : f32(ws_.graph_h[0].data(), s_.graph_h),
        bf16 ? b16(ws_.graph_h16[1].data(), s_.graph_h16) : f32(ws_.graph_h[1].data(), s_.graph_h)};
    float* u_new = ws_.u_new.data();
    chain(kt_, step, graphs_, nullptr, m_.core_global, u_rows, {}, graph_hidden, f32(u_new, s_.u_new), quant());

    update(nodes_, v, v_new, s_.v_new, node_in, s_.node_in);
    update(graphs_, u, u_new, s_.u_new, graph_in, s_.graph_in);
    if (bf16) {
      kt_.f32_bf16_cvt(nodes_, v, node_in, s_.node_in, ws_.node_in16.data(), s_.node_in16);
      kt_.f32_bf16_cvt(graphs_, u, graph_in, s_.graph_in, ws_.graph_in16.data(), s_.graph_in16);
    }
  }

  QuantRows edge_quantised() { return {ws_.e8.data(), ws_.e8_scale.data()}; }

  Int8Scratch quant() {
    return {{{ws_.quant[0].data(), ws_.quant_scale[0].data()}, {ws_.quant[1].data(), ws_.quant_scale[1].data()}},
            ws_.quant_block.data()};
  }

  // latent += update (residual) or latent = update.
  void update(std::size_t rows, int cols, const float* delta, std::size_t delta_stride, float* latent,
              std::size_t latent_stride) const {
    if (m_.residual) {
      kt_.f32_vadd(rows, cols, delta, delta_stride, latent, latent_stride);
    } else {
      kt_.f32_gather_add(rows, cols, delta, delta_stride, nullptr, nullptr, 0, nullptr, latent, latent_stride);
    }
  }

  void decode(GraphPrediction& out, bool edges) {
    const Rows node_hidden[2] = {f32(ws_.node_h[0].data(), s_.node_h), f32(ws_.node_h[1].data(), s_.node_h)};
    float* y = out.nodes.data() + n0_ * kNodeFeatures;
    chain(kt_, 0, nodes_, nullptr, m_.decoder_node, f32(ws_.node_in.data(), s_.node_in), {}, node_hidden,
          f32(y, kNodeFeatures), quant());
    finish(y, nodes_, m_.node_out_mean, m_.node_out_std, b_.nodes.data() + n0_ * kNodeFeatures, m_.delta);
    if (!edges || edges_ == 0) return;
    const Rows edge_hidden[2] = {f32(ws_.edge_h[0].data(), s_.edge_h), f32(ws_.edge_h[1].data(), s_.edge_h)};
    float* z = out.edges.data() + k0_ * kEdgeFeatures;
    chain(kt_, 0, edges_, nullptr, m_.decoder_edge, f32(ws_.e.data(), s_.e), {}, edge_hidden, f32(z, kEdgeFeatures),
          quant());
    finish(z, edges_, m_.edge_out_mean, m_.edge_out_std, b_.edges.data() + k0_ * kEdgeFeatures, m_.delta);
  }

  const PackedModel& m_;
  const kernels::KernelTable& kt_;
  const GraphBatch& b_;
  ChunkWorkspace& ws_;
  const ChunkWorkspace::Strides& s_;
  int g0_ = 0;
  std::int32_t n0_ = 0, k0_ = 0;
  std::size_t graphs_ = 0, nodes_ = 0, edges_ = 0;
  const std::int32_t* receiver_edges_ = nullptr;
  bool e8_ = false;  // the edge latents' quantised copy in ws_.e8 is kept current
};

}  // namespace

void forward_chunk(const PackedModel& model, const GraphBatch& batch, const Chunk& chunk, ChunkWorkspace& ws,
                   GraphPrediction& out, bool edges) {
  ChunkForward(model, batch, chunk, ws).run(out, edges);
}

}  // namespace pushgn::detail
