// The pushes of one split as graphs, built once and kept in compact arrays for batching.
#pragma once

#include <cstdint>
#include <span>

#include "pushgn/graph.hpp"
#include "pushgn/types.hpp"
#include "torch_model.hpp"

namespace pushgn::train {

// Graphs of a set of pushes with the matching after-push features (targets).
struct TrainingBatch {
  GraphTensors input;         // scene before the push, raw features
  torch::Tensor after_nodes;  // [n x 15] raw features of the scene after, same frame and order
  torch::Tensor after_edges;  // [m x 3]
};

// Pushes stored back to back: for each push the graph of the scene before and of the scene after,
// both built by append_push_graph with the same push (same frame, same edge order).
class PushGraphs {
 public:
  // Adds one push record. Throws Error if before and after differ in object count.
  void add(const PushRecord& record);
  // Number of pushes.
  std::int64_t size() const { return before_.graphs(); }
  // Objects of push i.
  int objects(std::int64_t i) const { return before_.node_offset[i + 1] - before_.node_offset[i]; }
  // The pushes `indices`, in that order, as one batch.
  TrainingBatch batch(std::span<const std::int64_t> indices) const;
  // Pushes [first, first + count) as one batch.
  TrainingBatch range(std::int64_t first, std::int64_t count) const;
  // CRC-32 over the stored features of all pushes (the data checksum of a training run).
  std::uint32_t checksum() const;
  // Feature normalisation from these pushes: inputs and targets (after - before in delta mode);
  // features without variance get std 1.
  Normalisation normalisation(OutputMode output) const;

 private:
  GraphBatch before_;
  std::vector<float> after_nodes_, after_edges_;
  GraphBatch scratch_;
};

}  // namespace pushgn::train
