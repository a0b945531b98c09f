// Batch validation and chunking (see batch_plan.hpp).
#include "exec/batch_plan.hpp"

#include <algorithm>
#include <string>

namespace pushgn::detail {
namespace {

void check_offsets(const std::vector<std::int32_t>& offset, const char* what, std::size_t graphs) {
  if (offset.size() != graphs + 1) {
    throw Error(std::string("graph batch: ") + what + "_offset has " + std::to_string(offset.size()) +
                " entries, expected " + std::to_string(graphs + 1));
  }
  if (offset[0] != 0)
    throw Error(std::string("graph batch: ") + what + "_offset[0] is " + std::to_string(offset[0]) + ", not 0");
  for (std::size_t g = 0; g < graphs; ++g) {
    if (offset[g + 1] < offset[g]) {
      throw Error(std::string("graph batch: ") + what + "_offset decreases at graph " + std::to_string(g));
    }
  }
}

}  // namespace

void validate_graph_batch(const GraphBatch& b, const NodeInputSchema& schema) {
  const bool pusher_inputs = schema.has(NodeInputGroup::pusher);
  if (b.node_offset.empty()) throw Error("graph batch: node_offset is empty (needs graphs + 1 entries)");
  const std::size_t graphs = b.node_offset.size() - 1;
  check_offsets(b.node_offset, "node", graphs);
  check_offsets(b.edge_offset, "edge", graphs);
  const std::size_t nodes = static_cast<std::size_t>(b.node_offset.back());
  const std::size_t edges = static_cast<std::size_t>(b.edge_offset.back());
  if (b.nodes.size() != nodes * kNodeFeatures) {
    throw Error("graph batch: " + std::to_string(b.nodes.size()) + " node features for " + std::to_string(nodes) +
                " nodes");
  }
  if (pusher_inputs && b.pushers.size() != graphs * kPusherFeatures) {
    throw Error("graph batch: " + std::to_string(b.pushers.size()) + " pusher features for " + std::to_string(graphs) +
                " graphs (" + std::to_string(kPusherFeatures) + " each: width, depth)");
  }
  for (std::size_t g = 0; pusher_inputs && g < graphs; ++g) {
    validate_pusher({b.pushers[g * kPusherFeatures], b.pushers[g * kPusherFeatures + 1]},
                    ("graph batch: pusher of graph " + std::to_string(g) + ":").c_str());
  }
  if (!b.shapes.empty() && b.shapes.size() != nodes * kShapeFeatures) {
    throw Error("graph batch: " + std::to_string(b.shapes.size()) + " shape features for " + std::to_string(nodes) +
                " nodes (" + std::to_string(kShapeFeatures) + " each, or none: all boxes)");
  }
  for (std::size_t i = 0; !schema.has(NodeInputGroup::shape) && i < b.shapes.size(); i += kShapeFeatures) {
    if (b.shapes[i] != 1.0f) {
      throw Error("graph batch: node " + std::to_string(i / kShapeFeatures) +
                  " is not a box, and the model reads boxes only (it has no shape inputs)");
    }
  }
  if (schema.has(NodeInputGroup::material) && b.materials.size() != nodes * kMaterialFeatures) {
    throw Error("graph batch: " + std::to_string(b.materials.size()) + " material features for " +
                std::to_string(nodes) + " nodes (" + std::to_string(kMaterialFeatures) +
                " each: ln friction, known, ln mass, known)");
  }
  if (b.edges.size() != edges * kEdgeFeatures) {
    throw Error("graph batch: " + std::to_string(b.edges.size()) + " edge features for " + std::to_string(edges) +
                " edges");
  }
  if (b.senders.size() != edges || b.receivers.size() != edges) {
    throw Error("graph batch: " + std::to_string(b.senders.size()) + " senders and " +
                std::to_string(b.receivers.size()) + " receivers for " + std::to_string(edges) + " edges");
  }
  for (std::size_t g = 0; g < graphs; ++g) {
    const std::int32_t lo = b.node_offset[g], hi = b.node_offset[g + 1];
    for (std::int32_t k = b.edge_offset[g]; k < b.edge_offset[g + 1]; ++k) {
      const std::int32_t s = b.senders[k], r = b.receivers[k];
      if (s < lo || s >= hi || r < lo || r >= hi) {
        throw Error("graph batch: edge " + std::to_string(k) + " (" + std::to_string(s) + " -> " + std::to_string(r) +
                    ") leaves graph " + std::to_string(g) + " (nodes " + std::to_string(lo) + ".." +
                    std::to_string(hi - 1) + ")");
      }
    }
  }
}

ChunkSize plan_chunks(const GraphBatch& b, int target_rows, int max_graphs, std::vector<Chunk>& chunks) {
  chunks.clear();
  ChunkSize most;
  const int graphs = b.graphs();
  for (int g = 0; g < graphs;) {
    Chunk c{g, g};
    long long rows = 0;
    while (c.last < graphs && c.last - c.first < max_graphs) {
      const long long add =
          (b.node_offset[c.last + 1] - b.node_offset[c.last]) + (b.edge_offset[c.last + 1] - b.edge_offset[c.last]);
      if (c.last > c.first && rows + add > target_rows) break;
      rows += add;
      ++c.last;
    }
    most.nodes = std::max(most.nodes, b.node_offset[c.last] - b.node_offset[c.first]);
    most.edges = std::max(most.edges, b.edge_offset[c.last] - b.edge_offset[c.first]);
    most.graphs = std::max(most.graphs, c.last - c.first);
    chunks.push_back(c);
    g = c.last;
  }
  return most;
}

}  // namespace pushgn::detail
