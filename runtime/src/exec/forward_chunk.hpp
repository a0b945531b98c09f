// The fast forward pass of one chunk of graphs: encode, the process steps, decode.
#pragma once

#include "exec/batch_plan.hpp"
#include "exec/chunk_workspace.hpp"
#include "exec/packed_model.hpp"

namespace pushgn::detail {

// Computes the rows of `out` that belong to the chunk's graphs (node outputs, and edge outputs
// when `edges`); `out` is already sized for the whole batch. `ws` must be reserved for it.
void forward_chunk(const PackedModel& model, const GraphBatch& batch, const Chunk& chunk, ChunkWorkspace& ws,
                   GraphPrediction& out, bool edges);

}  // namespace pushgn::detail
