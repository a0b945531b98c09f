// A training batch in plain arrays: the graphs of some pushes before, and their features after.
// What PushGraphs hands out; the torch backend copies it into tensors, the native one reads it.
#pragma once

#include <cstdint>
#include <vector>

namespace pushgn::train {

struct PushBatch {
  std::int32_t graphs = 0;
  std::vector<float> nodes, edges;                   // raw features before the push: [n x 15], [m x 3]
  std::vector<float> after_nodes, after_edges;       // raw features after, same frame and row order
  std::vector<std::int32_t> senders, receivers;      // [m], batch-global node rows
  std::vector<std::int32_t> node_graph, edge_graph;  // graph of each node [n] and edge [m]
  std::vector<float> pushers;                        // [graphs x 2]: each push's pusher width, depth (m)
  std::vector<float> shapes;                         // [n x 2]: each node's shape one-hot (box, cylinder)
  std::vector<float> materials;                      // [n x 4]: each node's material columns, after dropout

  std::int32_t total_nodes() const { return static_cast<std::int32_t>(node_graph.size()); }
  std::int32_t total_edges() const { return static_cast<std::int32_t>(edge_graph.size()); }
};

}  // namespace pushgn::train
