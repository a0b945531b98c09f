// Reference forward pass with Eigen; one row per node, edge or graph.
#include "model/reference_forward.hpp"

#include <Eigen/Core>
#include <array>
#include <vector>

#include "pushgn/node_inputs.hpp"
#include "pushgn/wiring.hpp"

namespace pushgn::detail {
namespace {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstRowVec = Eigen::Map<const Eigen::RowVectorXf>;

// y = act(scale[set] * (x W^T) + shift[set]) for every layer.
Matrix run_mlp(const std::vector<LayerParams>& layers, bool activate_final, int set, Matrix x) {
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const LayerParams& p = layers[l];
    const Eigen::Map<const Matrix> w(p.weight.data(), p.out, p.in);
    const ConstRowVec scale(p.scale.data() + set * p.out, p.out);
    const ConstRowVec shift(p.shift.data() + set * p.out, p.out);
    Matrix y = x * w.transpose();
    y = (y.array().rowwise() * scale.array()).rowwise() + shift.array();
    if (l + 1 < layers.size() || activate_final) y = y.cwiseMax(0.0f);
    x = std::move(y);
  }
  return x;
}

Matrix normalised(const float* raw, int rows, const FeatureNorm& norm) {
  const int cols = static_cast<int>(norm.mean.size());
  Matrix x = Eigen::Map<const Matrix>(raw, rows, cols);
  return (x.rowwise() - ConstRowVec(norm.mean.data(), cols)).array().rowwise() /
         ConstRowVec(norm.std.data(), cols).array();
}

// Denormalises decoder output and, in delta mode, adds the raw input features.
void finish(const Matrix& y, const FeatureNorm& norm, const float* raw_in, bool delta, std::vector<float>& out) {
  const int rows = static_cast<int>(y.rows()), cols = static_cast<int>(y.cols());
  Matrix x = (y.array().rowwise() * ConstRowVec(norm.std.data(), cols).array()).rowwise() +
             ConstRowVec(norm.mean.data(), cols).array();
  if (delta) x += Eigen::Map<const Matrix>(raw_in, rows, cols);
  out.assign(x.data(), x.data() + x.size());
}

}  // namespace

void reference_forward(const ModelParams& p, const GraphBatch& batch, GraphPrediction& out) {
  const Architecture& a = p.arch;
  const int graphs = batch.graphs(), nodes = batch.total_nodes(), edges = batch.total_edges();

  std::vector<int> node_graph(nodes), edge_graph(edges);
  for (int g = 0; g < graphs; ++g) {
    for (int i = batch.node_offset[g]; i < batch.node_offset[g + 1]; ++i) node_graph[i] = g;
    for (int k = batch.edge_offset[g]; k < batch.edge_offset[g + 1]; ++k) edge_graph[k] = g;
  }

  // Node input rows (docs/model.md, "Node inputs").
  Matrix node_x(nodes, a.node_in);
  write_node_inputs(node_input_schema(a),
                    {batch.nodes.data(), batch.pushers.data(), node_graph.data(),
                     batch.shapes.empty() ? nullptr : batch.shapes.data(), batch.materials.data()},
                    static_cast<std::size_t>(nodes), node_x.data());
  // Latents by set (pushgn/wiring.hpp), the step's input and the step's updates.
  std::array<Matrix, 3> latent, updated;
  const auto at = [](LatentSet s) { return static_cast<std::size_t>(s); };
  latent[at(LatentSet::node)] = run_mlp(p.mlps[kEncoderNode], a.mlps[kEncoderNode].activate_final, 0,
                                        normalised(node_x.data(), nodes, p.node_in));
  latent[at(LatentSet::edge)] = run_mlp(p.mlps[kEncoderEdge], a.mlps[kEncoderEdge].activate_final, 0,
                                        normalised(batch.edges.data(), edges, p.edge_in));
  latent[at(LatentSet::global)] = Matrix::Zero(graphs, a.global_latent);

  const int rows_of[3] = {edges, nodes, graphs};  // LatentSet order
  // The row of the source set each row of `rows` reads (gathered routes), or the row of `rows`
  // each source row adds into (pooled routes).
  const int* const indices[] = {nullptr, batch.senders.data(), batch.receivers.data(), edge_graph.data(),
                                node_graph.data()};  // BlockIndex order
  const auto index_of = [&](BlockRoute route, LatentSet rows, LatentSet source) {
    return indices[static_cast<int>(block_index(route, rows, source))];
  };

  for (int step = 0; step < a.steps; ++step) {
    for (const CoreUpdate& c : kCoreUpdates) {
      const int rows = rows_of[at(c.output)];
      Matrix in(rows, core_input_width(a, c.mlp));
      for (int b = 0; b < c.block_count; ++b) {
        const InputBlockSpec& spec = c.blocks[b];
        const Matrix& src = spec.updated ? updated[at(spec.source)] : latent[at(spec.source)];
        const int col = block_column(a, c, b), width = latent_width(a, spec.source);
        const int* index = index_of(spec.route, c.output, spec.source);
        if (spec.route == BlockRoute::own) {
          in.middleCols(col, width) = src;
        } else if (spec.route == BlockRoute::to_receiver || spec.route == BlockRoute::to_graph) {
          // Mean aggregation divides each pooled sum by its count (a count of 0 leaves the zero sum).
          Matrix pooled = Matrix::Zero(rows, width);
          std::vector<float> count(static_cast<std::size_t>(rows), 0.0f);
          for (int k = 0; k < src.rows(); ++k) {
            pooled.row(index[k]) += src.row(k);
            count[index[k]] += 1.0f;
          }
          const bool mean = pools_mean(a.aggregation, spec.route == BlockRoute::to_graph);
          for (int r = 0; r < rows && mean; ++r) {
            if (count[r] > 0) pooled.row(r) /= count[r];
          }
          in.middleCols(col, width) = pooled;
        } else {
          for (int r = 0; r < rows; ++r) in.block(r, col, 1, width) = src.row(index[r]);
        }
      }
      updated[at(c.output)] = run_mlp(p.mlps[c.mlp], a.mlps[c.mlp].activate_final, step, std::move(in));
    }
    for (std::size_t s = 0; s < latent.size(); ++s) {
      if (a.residual) {
        latent[s] += updated[s];
      } else {
        latent[s] = updated[s];
      }
    }
  }

  const bool delta = a.output == OutputMode::delta;
  finish(run_mlp(p.mlps[kDecoderNode], a.mlps[kDecoderNode].activate_final, 0, latent[at(LatentSet::node)]), p.node_out,
         batch.nodes.data(), delta, out.nodes);
  finish(run_mlp(p.mlps[kDecoderEdge], a.mlps[kDecoderEdge].activate_final, 0, latent[at(LatentSet::edge)]), p.edge_out,
         batch.edges.data(), delta, out.edges);
}

}  // namespace pushgn::detail
