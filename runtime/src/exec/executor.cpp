// Batched executor (see executor.hpp).
#include "exec/executor.hpp"

#include <algorithm>

#include "exec/forward_chunk.hpp"
#include "exec/pack_cache.hpp"

namespace pushgn::detail {

Executor::Executor(const Model& model, const ExecutorConfig& config)
    : config_(config),
      model_(ModelAccess::packed(model, kernels::kernel_table(config.isa), config.precision)),
      runner_(std::max(1, config.threads), config.caller_pool),
      workspaces_(static_cast<std::size_t>(runner_.slots())) {}

void Executor::run_chunk(void* context, int index, int slot) {
  Executor& self = *static_cast<Executor*>(context);
  forward_chunk(*self.model_, *self.batch_, self.chunks_[index], self.workspaces_[slot], *self.out_, self.edges_);
}

void Executor::run(const GraphBatch& batch, GraphPrediction& out, bool edges) {
  validate_graph_batch(batch, model_->node_inputs);
  const long long rows = static_cast<long long>(batch.total_nodes()) + batch.total_edges();
  const long long slots = runner_.slots();
  long long target = std::clamp<long long>(rows / (4 * slots), config_.chunk_rows_min, config_.chunk_rows_max);
  // A batch smaller than one minimum chunk per thread (200 one-object scenes are 200 rows) is
  // still spread over every thread, in chunks of at least kSmallChunkRows.
  if (rows < slots * config_.chunk_rows_min)
    target = std::max<long long>(ExecutorConfig::kSmallChunkRows, (rows + slots - 1) / slots);
  const ChunkSize most = plan_chunks(batch, static_cast<int>(target), config_.chunk_graphs, chunks_);
  out.nodes.resize(static_cast<std::size_t>(batch.total_nodes()) * kNodeFeatures);
  out.edges.resize(edges ? static_cast<std::size_t>(batch.total_edges()) * kEdgeFeatures : 0);
  const std::size_t used = std::min(workspaces_.size(), chunks_.size());
  for (std::size_t t = 0; t < used; ++t) workspaces_[t].reserve(*model_, most);
  batch_ = &batch;
  out_ = &out;
  edges_ = edges;
  runner_.run(static_cast<int>(chunks_.size()), &Executor::run_chunk, this);
  batch_ = nullptr;
  out_ = nullptr;
}

}  // namespace pushgn::detail
