// The batched executor: the model packed for one kernel table (shared with every executor of
// the same Model), a task runner over chunks of graphs, and one workspace per runner slot. Results
// are the same bytes for any thread count.
#pragma once

#include <memory>
#include <vector>

#include "exec/batch_plan.hpp"
#include "exec/chunk_workspace.hpp"
#include "exec/packed_model.hpp"
#include "exec/task_runner.hpp"

namespace pushgn::detail {

struct ExecutorConfig {
  kernels::Isa isa = kernels::Isa::scalar;
  Precision precision = Precision::fp32;
  int threads = 1;                 // >= 1, the caller included
  CallerThreadPool caller_pool{};  // parallel_for set: runs there instead
  // Nodes + edges per chunk: about a quarter of a thread's share of the batch, within these
  // bounds (a larger graph gets a chunk of its own). Bigger chunks reuse each weight panel over
  // more rows; smaller ones balance threads. Results do not depend on the chunking: every row's
  // arithmetic is the same whatever rows share its kernel calls.
  int chunk_rows_min = 256, chunk_rows_max = 768;
  static constexpr int kSmallChunkRows = 32;  // the least rows per chunk of a batch spread thinner
  int chunk_graphs = 256;                     // graphs per chunk at most
};

class Executor {
 public:
  // Runs `model` packed for config.isa (which this CPU must support): the model's shared
  // packing, made now if it is the first of its kind.
  Executor(const Model& model, const ExecutorConfig& config);

  // Forward pass of `batch` into out (node rows; edge rows too when `edges`, else out.edges is
  // emptied). Throws Error for an inconsistent batch.
  void run(const GraphBatch& batch, GraphPrediction& out, bool edges);

  const ExecutorConfig& config() const { return config_; }

 private:
  static void run_chunk(void* context, int index, int thread);

  ExecutorConfig config_;
  std::shared_ptr<const PackedModel> model_;
  TaskRunner runner_;
  std::vector<ChunkWorkspace> workspaces_;
  std::vector<Chunk> chunks_;
  const GraphBatch* batch_ = nullptr;  // of the run in progress
  GraphPrediction* out_ = nullptr;
  bool edges_ = false;
};

}  // namespace pushgn::detail
