// The oneDNN peer of pushgn-bench: the same folded model on oneDNN's matmul primitives, written
// as a skilled user would (docs/performance.md): every primitive and reordered weight made before
// timing, each step's scale folded into its weights and its shift into the bias, ReLU and the
// gathered sender/receiver/graph terms of the split first layers as post-ops, oneDNN's own
// threads (OpenMP) over the batch.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pushgn/model.hpp"

namespace pushgn::bench {

class OnednnPeer {
 public:
  // Folds and keeps the model's weights (primitives come with the batch shape, in prepare).
  explicit OnednnPeer(const ModelParams& params);
  ~OnednnPeer();
  // Threads of the following runs (OpenMP, oneDNN's runtime in Debian's build).
  static void set_threads(int threads);
  // Creates the primitives for this batch's shapes and copies its inputs (not timed).
  void prepare(const GraphBatch& batch);
  // One forward pass of the prepared batch: node and edge outputs.
  void run();
  // Denormalised node outputs of the last run, as GraphPrediction::nodes (for the output check).
  std::vector<float> last_nodes() const;
  // "oneDNN 2.6.3" and the like.
  static std::string version();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgn::bench
