// Pre-built push graphs and their batching.
#include "trainer/push_graphs.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "pushgn/checksum.hpp"
#include "pushgn/random_bits.hpp"

namespace pushgn::train {
namespace {

// Features whose std is below this are constant in the data (e.g. size deltas): std 1 instead.
constexpr double kConstantStd = 1e-6;

// Sums per column of rows of width `cols`, row by row in order (so that chunked input sums alike).
struct ColumnSums {
  explicit ColumnSums(int cols) : sum(cols, 0.0), sum_sq(cols, 0.0) {}
  // Adds the rows of x (minus `minus`, same shape, where given).
  void add(const float* x, const float* minus, std::size_t rows) {
    const int cols = static_cast<int>(sum.size());
    for (std::size_t r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const double v = double(x[r * cols + c]) - (minus ? double(minus[r * cols + c]) : 0.0);
        sum[c] += v;
        sum_sq[c] += v * v;
      }
    }
    count += rows;
  }
  // Mean and std per column; a varying column's std is at least `min_std`.
  FeatureNorm norm(double min_std) const;
  std::vector<double> sum, sum_sq;
  std::size_t count = 0;
};

FeatureNorm ColumnSums::norm(double min_std) const {
  const std::size_t rows = count;
  const int cols = static_cast<int>(sum.size());
  FeatureNorm n;
  for (int c = 0; c < cols; ++c) {
    const double mean = rows ? sum[c] / rows : 0.0;
    const double var = rows ? std::max(0.0, sum_sq[c] / rows - mean * mean) : 0.0;
    const double std = std::sqrt(var);
    n.mean.push_back(static_cast<float>(mean));
    n.std.push_back(static_cast<float>(std < kConstantStd ? 1.0 : std::max(std, min_std)));
  }
  return n;
}

// Mean and std per column of `rows` rows of width `cols`; `minus` (same shape) is subtracted first.
FeatureNorm column_stats(const std::vector<float>& x, const std::vector<float>* minus, int cols, double min_std) {
  ColumnSums sums(cols);
  sums.add(x.data(), minus ? minus->data() : nullptr, x.size() / static_cast<std::size_t>(cols));
  return sums.norm(min_std);
}

// A uniform number in [0, 1) from a hash of four values (splitmix64 steps): the material dropout's draw.
double hashed_uniform(std::uint64_t seed, std::uint64_t push, std::uint64_t object, std::uint64_t quantity) {
  std::uint64_t z = seed;
  for (std::uint64_t v : {push, object, quantity}) {
    z += 0x9E3779B97F4A7C15ull + v;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
  }
  return unit_double(z);
}

}  // namespace

void mirror_push_features(std::span<float> nodes, std::span<float> edges) {
  for (std::size_t r = 0; r + kNodeFeatures <= nodes.size(); r += kNodeFeatures) {
    for (int c : kMirroredNodeFeatures) nodes[r + c] = -nodes[r + c];
  }
  for (std::size_t r = 0; r + kEdgeFeatures <= edges.size(); r += kEdgeFeatures) {
    for (int c : kMirroredEdgeFeatures) edges[r + c] = -edges[r + c];
  }
}

GraphBatch to_graph_batch(const PushBatch& b) {
  GraphBatch g;
  g.node_offset.assign(static_cast<std::size_t>(b.graphs) + 1, 0);
  g.edge_offset.assign(static_cast<std::size_t>(b.graphs) + 1, 0);
  for (std::int32_t graph : b.node_graph) ++g.node_offset[static_cast<std::size_t>(graph) + 1];
  for (std::int32_t graph : b.edge_graph) ++g.edge_offset[static_cast<std::size_t>(graph) + 1];
  std::partial_sum(g.node_offset.begin(), g.node_offset.end(), g.node_offset.begin());
  std::partial_sum(g.edge_offset.begin(), g.edge_offset.end(), g.edge_offset.begin());
  g.nodes = b.nodes;
  g.edges = b.edges;
  g.senders = b.senders;
  g.receivers = b.receivers;
  g.pushers = b.pushers;
  g.shapes = b.shapes;
  g.materials = b.materials;
  return g;
}

void PushGraphs::add(const PushRecord& record, const Pusher& pusher) {
  if (record.before.objects.size() != record.after.objects.size()) {
    throw Error("push record: " + std::to_string(record.before.objects.size()) + " objects before but " +
                std::to_string(record.after.objects.size()) + " after");
  }
  const std::size_t first_node = before_.node_axes.size();
  append_push_graph(before_, record.before, record.push, frames_, pusher, edge_radius_);
  prior_materials_.resize(before_.materials.size());
  for (std::size_t i = 0; i < record.before.objects.size(); ++i) {
    Object unknown = record.before.objects[i];
    unknown.friction.reset();
    unknown.mass.reset();
    material_features(unknown, &prior_materials_[(first_node + i) * kMaterialFeatures]);
  }
  scratch_.clear();
  append_push_graph(scratch_, record.after, record.push, before_, before_.graphs() - 1);
  after_nodes_.insert(after_nodes_.end(), scratch_.nodes.begin(), scratch_.nodes.end());
  after_edges_.insert(after_edges_.end(), scratch_.edges.begin(), scratch_.edges.end());
}

PushBatch PushGraphs::batch(std::span<const std::int64_t> indices, std::span<const std::uint8_t> mirror,
                            const MaterialDropout& dropout) const {
  if (!mirror.empty() && mirror.size() != indices.size()) throw Error("push graphs: one mirror flag per push expected");
  std::int64_t nodes = 0, edges = 0;
  for (std::int64_t p : indices) {
    nodes += before_.node_offset[p + 1] - before_.node_offset[p];
    edges += before_.edge_offset[p + 1] - before_.edge_offset[p];
  }
  PushBatch b;
  b.graphs = static_cast<std::int32_t>(indices.size());
  b.nodes.resize(static_cast<std::size_t>(nodes) * kNodeFeatures);
  b.after_nodes.resize(b.nodes.size());
  b.edges.resize(static_cast<std::size_t>(edges) * kEdgeFeatures);
  b.after_edges.resize(b.edges.size());
  b.senders.resize(static_cast<std::size_t>(edges));
  b.receivers.resize(static_cast<std::size_t>(edges));
  b.node_graph.resize(static_cast<std::size_t>(nodes));
  b.edge_graph.resize(static_cast<std::size_t>(edges));
  b.pushers.resize(indices.size() * kPusherFeatures);
  b.shapes.resize(static_cast<std::size_t>(nodes) * kShapeFeatures);
  b.materials.resize(static_cast<std::size_t>(nodes) * kMaterialFeatures);
  float *xn = b.nodes.data(), *xe = b.edges.data();
  float *yn = b.after_nodes.data(), *ye = b.after_edges.data();
  std::int32_t *snd = b.senders.data(), *rcv = b.receivers.data();
  std::int32_t *ng = b.node_graph.data(), *eg = b.edge_graph.data();

  std::int64_t node_base = 0, edge_base = 0;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::int64_t p = indices[k];
    const std::int32_t n0 = before_.node_offset[p], n1 = before_.node_offset[p + 1];
    const std::int32_t e0 = before_.edge_offset[p], e1 = before_.edge_offset[p + 1];
    // Pointer ranges, not &v[i]: a batch of one-object graphs has no edges, and v[i] of an empty
    // (or one-past-the-end) element is undefined.
    auto rows = [](const std::vector<float>& v, std::int32_t first, std::int32_t end, int width) {
      return std::pair(v.data() + std::size_t(first) * width, v.data() + std::size_t(end) * width);
    };
    const auto [bn0, bn1] = rows(before_.nodes, n0, n1, kNodeFeatures);
    const auto [an0, an1] = rows(after_nodes_, n0, n1, kNodeFeatures);
    const auto [be0, be1] = rows(before_.edges, e0, e1, kEdgeFeatures);
    const auto [ae0, ae1] = rows(after_edges_, e0, e1, kEdgeFeatures);
    std::copy(bn0, bn1, xn + node_base * kNodeFeatures);
    std::copy(an0, an1, yn + node_base * kNodeFeatures);
    std::copy(be0, be1, xe + edge_base * kEdgeFeatures);
    std::copy(ae0, ae1, ye + edge_base * kEdgeFeatures);
    if (!mirror.empty() && mirror[k]) {
      const std::size_t nf = static_cast<std::size_t>(n1 - n0) * kNodeFeatures;
      const std::size_t ef = static_cast<std::size_t>(e1 - e0) * kEdgeFeatures;
      mirror_push_features({xn + node_base * kNodeFeatures, nf}, {xe + edge_base * kEdgeFeatures, ef});
      mirror_push_features({yn + node_base * kNodeFeatures, nf}, {ye + edge_base * kEdgeFeatures, ef});
    }
    for (int c = 0; c < kPusherFeatures; ++c)
      b.pushers[k * kPusherFeatures + c] = before_.pushers[p * kPusherFeatures + c];
    std::copy(before_.shapes.begin() + std::ptrdiff_t(n0) * kShapeFeatures,
              before_.shapes.begin() + std::ptrdiff_t(n1) * kShapeFeatures,
              b.shapes.begin() + node_base * kShapeFeatures);
    for (std::int32_t i = n0; i < n1; ++i) {
      ng[node_base + i - n0] = static_cast<std::int32_t>(k);
      const float* told = &before_.materials[std::size_t(i) * kMaterialFeatures];
      const float* prior = &prior_materials_[std::size_t(i) * kMaterialFeatures];
      float* m = &b.materials[std::size_t(node_base + i - n0) * kMaterialFeatures];
      std::copy_n(told, kMaterialFeatures, m);
      // Columns (value, known) per quantity: 0-1 friction, 2-3 mass.
      for (int q = 0; dropout.probability > 0 && q < 2; ++q) {
        if (hashed_uniform(dropout.seed, std::uint64_t(p), std::uint64_t(i - n0), std::uint64_t(q)) <
            dropout.probability) {
          m[2 * q] = prior[2 * q];
          m[2 * q + 1] = prior[2 * q + 1];
        }
      }
    }
    for (std::int32_t j = e0; j < e1; ++j) {
      snd[edge_base + j - e0] = static_cast<std::int32_t>(before_.senders[j] - n0 + node_base);
      rcv[edge_base + j - e0] = static_cast<std::int32_t>(before_.receivers[j] - n0 + node_base);
      eg[edge_base + j - e0] = static_cast<std::int32_t>(k);
    }
    node_base += n1 - n0;
    edge_base += e1 - e0;
  }
  return b;
}

PushBatch PushGraphs::range(std::int64_t first, std::int64_t count) const {
  std::vector<std::int64_t> indices(static_cast<std::size_t>(count));
  std::iota(indices.begin(), indices.end(), first);
  return batch(indices);
}

std::uint32_t PushGraphs::checksum() const {
  auto bytes = [](const auto& v) { return std::as_bytes(std::span(v)); };
  std::uint32_t crc = crc32(bytes(before_.node_offset));
  for (const auto* v : {&before_.nodes, &before_.edges, &after_nodes_, &after_edges_}) crc = crc32(bytes(*v), crc);
  // Shapes and materials only where some node is not a box or has material told: box data without
  // material keeps its checksum.
  const bool all_boxes = std::all_of(before_.shapes.begin(), before_.shapes.end(), [n = 0](float v) mutable {
    return v == ((n++ % kShapeFeatures) == 0 ? 1.0f : 0.0f);
  });
  if (!all_boxes) crc = crc32(bytes(before_.shapes), crc);
  if (before_.materials != prior_materials_) crc = crc32(bytes(before_.materials), crc);
  // The pushers only when one differs from the default: data without them keeps its checksum.
  const Pusher fallback;
  for (std::size_t i = 0; i < before_.pushers.size(); ++i) {
    if (before_.pushers[i] != static_cast<float>(i % 2 ? fallback.depth : fallback.width)) {
      return crc32(bytes(before_.pushers), crc);
    }
  }
  return crc;
}

Normalisation PushGraphs::normalisation(OutputMode output, double min_std, const NodeInputSchema& schema) const {
  const bool delta = output == OutputMode::delta;
  // node_in over the schema's rows, as the model reads them, in chunks of pushes (bounded memory).
  ColumnSums node_in(schema.width());
  constexpr std::int64_t kChunk = 4096;
  std::vector<float> rows;
  for (std::int64_t first = 0; first < size(); first += kChunk) {
    const PushBatch b = range(first, std::min(kChunk, size() - first));
    rows.resize(static_cast<std::size_t>(b.total_nodes()) * static_cast<std::size_t>(schema.width()));
    write_node_inputs(schema,
                      {b.nodes.data(), b.pushers.data(), b.node_graph.data(), b.shapes.data(), b.materials.data()},
                      static_cast<std::size_t>(b.total_nodes()), rows.data());
    node_in.add(rows.data(), nullptr, static_cast<std::size_t>(b.total_nodes()));
  }
  return {node_in.norm(min_std), column_stats(before_.edges, nullptr, kEdgeFeatures, min_std),
          column_stats(after_nodes_, delta ? &before_.nodes : nullptr, kNodeFeatures, min_std),
          column_stats(after_edges_, delta ? &before_.edges : nullptr, kEdgeFeatures, min_std)};
}

}  // namespace pushgn::train
