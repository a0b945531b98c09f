// The encode-process-decode control flow of docs/model.md, written once for both torch modules.
// Private to the trainer library.
#pragma once

#include <torch/torch.h>

#include "torch_model.hpp"

namespace pushgn::train::detail {

// (x - mean) / std, row-broadcast.
inline torch::Tensor normalised(const torch::Tensor& x, const torch::Tensor& mean, const torch::Tensor& std) {
  return (x - mean) / std;
}

// Denormalises decoder output y; in delta mode adds the raw input features.
inline torch::Tensor denormalised(const torch::Tensor& y, const torch::Tensor& mean, const torch::Tensor& std,
                                  const torch::Tensor& raw_in, bool delta) {
  torch::Tensor x = y * std + mean;
  return delta ? x + raw_in : x;
}

// Runs the network on normalised inputs; run_mlp(MlpId, set, x) applies one MLP. Returns the
// normalised decoder outputs.
template <class RunMlp>
NetworkOutput run_graph_network(const Architecture& a, const GraphTensors& g, const torch::Tensor& node_x,
                                const torch::Tensor& edge_x, RunMlp&& run_mlp) {
  const std::int64_t nodes = node_x.size(0);
  const auto opts = node_x.options();
  torch::Tensor v = run_mlp(kEncoderNode, 0, node_x);
  torch::Tensor e = run_mlp(kEncoderEdge, 0, edge_x);
  torch::Tensor u = torch::zeros({g.graphs, a.global_latent}, opts);

  // Mean aggregation divides each pooled sum by its count, clamped to 1 (a zero count pooled a zero sum).
  const bool mean = a.aggregation == Aggregation::mean;
  const auto counts = [&](std::int64_t rows, const torch::Tensor& index) {
    return torch::zeros({rows, 1}, opts).index_add(0, index, torch::ones({index.size(0), 1}, opts)).clamp_min(1);
  };
  torch::Tensor in_degree, graph_nodes, graph_edges;
  if (mean) {
    in_degree = counts(nodes, g.receivers);
    graph_nodes = counts(g.graphs, g.node_graph);
    graph_edges = counts(g.graphs, g.edge_graph);
  }

  for (int step = 0; step < a.steps; ++step) {
    // Edge update on [e, v_sender, v_receiver, u].
    const torch::Tensor e_new = run_mlp(
        kCoreEdge, step,
        torch::cat({e, v.index_select(0, g.senders), v.index_select(0, g.receivers), u.index_select(0, g.edge_graph)},
                   1));
    // Node update on [v, sum (or mean) of incoming e', u].
    torch::Tensor incoming = torch::zeros({nodes, a.edge_latent}, opts).index_add(0, g.receivers, e_new);
    if (mean) incoming = incoming / in_degree;
    const torch::Tensor v_new = run_mlp(kCoreNode, step, torch::cat({v, incoming, u.index_select(0, g.node_graph)}, 1));
    // Global update on [u, sum v', sum e'] (or the means).
    torch::Tensor v_sum = torch::zeros({g.graphs, a.node_latent}, opts).index_add(0, g.node_graph, v_new);
    torch::Tensor e_sum = torch::zeros({g.graphs, a.edge_latent}, opts).index_add(0, g.edge_graph, e_new);
    if (mean) {
      v_sum = v_sum / graph_nodes;
      e_sum = e_sum / graph_edges;
    }
    const torch::Tensor u_new = run_mlp(kCoreGlobal, step, torch::cat({u, v_sum, e_sum}, 1));

    if (a.residual) {
      e = e + e_new;
      v = v + v_new;
      u = u + u_new;
    } else {
      e = e_new;
      v = v_new;
      u = u_new;
    }
  }
  return {run_mlp(kDecoderNode, 0, v), run_mlp(kDecoderEdge, 0, e)};
}

}  // namespace pushgn::train::detail
