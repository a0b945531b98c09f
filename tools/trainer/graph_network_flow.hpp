// The encode-process-decode control flow of docs/model.md, written once for both torch modules.
// Private to the trainer library.
#pragma once

#include <torch/torch.h>

#include <array>
#include <utility>
#include <vector>

#include "pushgn/wiring.hpp"
#include "trainer/torch_model.hpp"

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

// Runs the network on normalised inputs, following pushgn/wiring.hpp; run_mlp(MlpId, set, x)
// applies one MLP. Returns the normalised decoder outputs.
template <class RunMlp>
NetworkOutput run_graph_network(const Architecture& a, const GraphTensors& g, const torch::Tensor& node_x,
                                const torch::Tensor& edge_x, RunMlp&& run_mlp) {
  const auto opts = node_x.options();
  const auto at = [](LatentSet s) { return static_cast<std::size_t>(s); };
  std::array<torch::Tensor, 3> latent, updated;  // by LatentSet: the step's input and its updates
  latent[at(LatentSet::node)] = run_mlp(kEncoderNode, 0, node_x);
  latent[at(LatentSet::edge)] = run_mlp(kEncoderEdge, 0, edge_x);
  latent[at(LatentSet::global)] = torch::zeros({g.graphs, a.global_latent}, opts);
  const std::int64_t rows_of[3] = {edge_x.size(0), node_x.size(0), g.graphs};  // LatentSet order

  // The index of a gathered block (row -> source row) or a pooled one (source row -> row).
  const torch::Tensor* const indices[] = {nullptr, &g.senders, &g.receivers, &g.edge_graph,
                                          &g.node_graph};  // BlockIndex order
  const auto index_of = [&](BlockRoute route, LatentSet rows, LatentSet source) -> const torch::Tensor& {
    return *indices[static_cast<int>(block_index(route, rows, source))];
  };
  // Mean aggregation divides each pooled sum by its count, clamped to 1 (a zero count pooled a zero sum).
  // Counted once per index (receivers, node_graph, edge_graph), not per step.
  std::vector<std::pair<const torch::Tensor*, torch::Tensor>> count_cache;
  count_cache.reserve(3);  // the references handed out stay valid
  const auto counts = [&](std::int64_t rows, const torch::Tensor& index) -> const torch::Tensor& {
    for (const auto& [key, count] : count_cache) {
      if (key == &index) return count;
    }
    count_cache.emplace_back(
        &index, torch::zeros({rows, 1}, opts).index_add(0, index, torch::ones({index.size(0), 1}, opts)).clamp_min(1));
    return count_cache.back().second;
  };

  for (int step = 0; step < a.steps; ++step) {
    for (const CoreUpdate& c : kCoreUpdates) {
      const std::int64_t rows = rows_of[at(c.output)];
      std::vector<torch::Tensor> blocks;
      for (int b = 0; b < c.block_count; ++b) {
        const InputBlockSpec& spec = c.blocks[b];
        const torch::Tensor& src = spec.updated ? updated[at(spec.source)] : latent[at(spec.source)];
        if (spec.route == BlockRoute::own) {
          blocks.push_back(src);
          continue;
        }
        const torch::Tensor& index = index_of(spec.route, c.output, spec.source);
        if (spec.route == BlockRoute::to_receiver || spec.route == BlockRoute::to_graph) {
          torch::Tensor pooled = torch::zeros({rows, src.size(1)}, opts).index_add(0, index, src);
          const bool mean = pools_mean(a.aggregation, spec.route == BlockRoute::to_graph);
          blocks.push_back(mean ? pooled / counts(rows, index) : pooled);
        } else {
          blocks.push_back(src.index_select(0, index));
        }
      }
      updated[at(c.output)] = run_mlp(c.mlp, step, torch::cat(blocks, 1));
    }
    for (std::size_t s = 0; s < latent.size(); ++s) latent[s] = a.residual ? latent[s] + updated[s] : updated[s];
  }
  return {run_mlp(kDecoderNode, 0, latent[at(LatentSet::node)]), run_mlp(kDecoderEdge, 0, latent[at(LatentSet::edge)])};
}

}  // namespace pushgn::train::detail
