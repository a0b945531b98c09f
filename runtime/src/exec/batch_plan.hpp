// Checking a GraphBatch and cutting it into chunks of whole graphs, the unit of work of one
// thread. Chunk boundaries depend on the batch alone, never on the thread count, so results are
// the same bytes for any number of threads.
#pragma once

#include <vector>

#include "pushgn/graph.hpp"
#include "pushgn/node_inputs.hpp"

namespace pushgn::detail {

// Graphs [first, last) of a batch.
struct Chunk {
  int first = 0, last = 0;
};

// Rows of the largest chunk: what a thread's workspace must hold.
struct ChunkSize {
  int nodes = 0, edges = 0, graphs = 0;
};

// Throws Error naming the first inconsistency: offsets that do not start at 0, decrease or
// disagree with the feature arrays, sender/receiver lists of the wrong length, or an edge whose
// sender or receiver lies outside its own graph; shape rows of the wrong length, or a cylinder for a
// schema without the shape group; for a schema with the pusher or material group, those rows missing
// (pushers outside validate_pusher's range); other models never read them.
void validate_graph_batch(const GraphBatch& batch, const NodeInputSchema& schema);

// Splits `batch` into consecutive chunks of at most `target_rows` nodes + edges (a larger graph
// gets a chunk of its own) and at most `max_graphs` graphs; `chunks` keeps its capacity.
ChunkSize plan_chunks(const GraphBatch& batch, int target_rows, int max_graphs, std::vector<Chunk>& chunks);

}  // namespace pushgn::detail
