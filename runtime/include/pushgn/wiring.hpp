// The graph network's wiring (docs/model.md, "Wiring"): which latents each core MLP of a process
// step reads, in which column order and through which index. Written once here; the reference
// forward pass, the torch trainer and the native trainer's forward and backward walk it, and the
// fast path derives its split first layers from its block columns.
//
//   for (const CoreUpdate& c : kCoreUpdates) {            // edge, then node, then global
//     for (int b = 0; b < c.block_count; ++b) {           // c.mlp's input blocks, in column order
//       const InputBlockSpec& in = c.blocks[b];           // e.g. {node, step input, sender}
//       ... columns [block_column(arch, c, b), + latent_width(arch, in.source)) ...
//     }
//   }
#pragma once

#include <array>

#include "pushgn/model.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")

namespace pushgn {

// The three kinds of latent rows: one per edge, per node and per graph.
enum class LatentSet { edge, node, global };

// How the rows of an input block map onto the rows the core MLP computes.
enum class BlockRoute {
  own,          // row for row: the MLP's own latent
  sender,       // gathered: each edge's sender node
  receiver,     // gathered: each edge's receiver node
  graph,        // gathered: each row's graph
  to_receiver,  // pooled: the sum (or, with mean aggregation, the mean) over each node's incoming edges
  to_graph,     // pooled: the sum (or mean: mean and graph_mean aggregation) over each graph's rows
};

// One input block of a core MLP.
struct InputBlockSpec {
  LatentSet source;
  bool updated;  // this step's new latent (computed earlier in the step), not the step's input
  BlockRoute route;
};

// One core MLP's update: the latent it writes and its input blocks in column order.
struct CoreUpdate {
  MlpId mlp;
  LatentSet output;
  int block_count;
  std::array<InputBlockSpec, 4> blocks;
};

// A process step, in update order (Battaglia et al. 2018's full GN block, as the paper uses it):
//   e' = core.edge([e, v[sender], v[receiver], u[graph]])
//   v' = core.node([v, pool_receiver(e'), u[graph]])
//   u' = core.global([u, pool_graph(v'), pool_graph(e')])
// then e, v, u += e', v', u' (residual) or are replaced by them.
inline constexpr std::array<CoreUpdate, 3> kCoreUpdates = {{
    {kCoreEdge,
     LatentSet::edge,
     4,
     {{{LatentSet::edge, false, BlockRoute::own},
       {LatentSet::node, false, BlockRoute::sender},
       {LatentSet::node, false, BlockRoute::receiver},
       {LatentSet::global, false, BlockRoute::graph}}}},
    {kCoreNode,
     LatentSet::node,
     3,
     {{{LatentSet::node, false, BlockRoute::own},
       {LatentSet::edge, true, BlockRoute::to_receiver},
       {LatentSet::global, false, BlockRoute::graph}}}},
    {kCoreGlobal,
     LatentSet::global,
     3,
     {{{LatentSet::global, false, BlockRoute::own},
       {LatentSet::node, true, BlockRoute::to_graph},
       {LatentSet::edge, true, BlockRoute::to_graph}}}},
}};

// The index array a block routes through: gathered blocks read source row index[r] for row r,
// pooled blocks add source row k into row index[k]; `own` needs none.
enum class BlockIndex { none, senders, receivers, edge_graph, node_graph };

// The index of a block with `route` and `source` in an update that writes `rows`.
constexpr BlockIndex block_index(BlockRoute route, LatentSet rows, LatentSet source) {
  switch (route) {
    case BlockRoute::sender:
      return BlockIndex::senders;
    case BlockRoute::receiver:
    case BlockRoute::to_receiver:
      return BlockIndex::receivers;
    case BlockRoute::graph:
      return rows == LatentSet::edge ? BlockIndex::edge_graph : BlockIndex::node_graph;
    case BlockRoute::to_graph:
      return source == LatentSet::edge ? BlockIndex::edge_graph : BlockIndex::node_graph;
    case BlockRoute::own:
      break;
  }
  return BlockIndex::none;
}

// The width of latent set `s` in `arch`.
int latent_width(const Architecture& arch, LatentSet s);

// The update of core MLP `mlp` (kCoreEdge, kCoreNode or kCoreGlobal); throws Error for another MLP.
const CoreUpdate& core_update(MlpId mlp);

// The first input column of block `b` of update `c`.
int block_column(const Architecture& arch, const CoreUpdate& c, int b);

// The input width of core MLP `mlp`: the sum of its blocks' latent widths.
int core_input_width(const Architecture& arch, MlpId mlp);

}  // namespace pushgn

#pragma GCC visibility pop
