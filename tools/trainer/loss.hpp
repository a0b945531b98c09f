// The training loss of docs/model.md ("Loss"), defined once: the mean squared error over the node
// features but the size (the first kLossNodeFeatures columns) plus the mean squared error over all
// edge features, both on normalised outputs; a batch without edges has no edge term. The native
// trainer (with its gradient) and the validation loss accumulate through SquaredErrorLoss; the
// torch trainer's tensor form (torch_loss.hpp) is tested equal to it.
#pragma once

#include <cstdint>

#include "trainer/normalisation.hpp"

namespace pushgn::train {

class SquaredErrorLoss {
 public:
  // A loss over `nodes` node rows and `edges` edge rows (more may be added).
  SquaredErrorLoss(std::int64_t nodes = 0, std::int64_t edges = 0) { add_rows(nodes, edges); }

  // Counts more rows, whose errors are added next.
  void add_rows(std::int64_t nodes, std::int64_t edges) {
    nodes_ += nodes;
    edges_ += edges;
    node_terms_ = double(nodes_) * kLossNodeFeatures;
    edge_terms_ = double(edges_) * kEdgeFeatures;
  }
  // Adds the error d = output - target of one node feature in the loss's columns.
  void add_node(double d) { node_sq_ += d * d; }
  // Adds the error of one edge feature.
  void add_edge(double d) { edge_sq_ += d * d; }
  // d loss / d output of a node feature with error d.
  double node_gradient(double d) const { return 2 * d / node_terms_; }
  // d loss / d output of an edge feature with error d.
  double edge_gradient(double d) const { return 2 * d / edge_terms_; }
  // The loss of the errors added so far.
  double value() const { return node_sq_ / node_terms_ + (edge_terms_ > 0 ? edge_sq_ / edge_terms_ : 0.0); }

 private:
  std::int64_t nodes_ = 0, edges_ = 0;
  double node_terms_ = 0, edge_terms_ = 0;
  double node_sq_ = 0, edge_sq_ = 0;
};

}  // namespace pushgn::train
