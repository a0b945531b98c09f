// Node inputs: what a model reads of each node, as a list of named column groups (docs/model.md,
// "Node inputs"). Every forward pass (the reference, the fast path, both trainers) builds its node
// input rows through write_node_inputs, so a new input is one new group here, not a branch in each.
//
//   pushgn::Architecture arch = pushgn::Architecture::paper();
//   arch.set_pusher_inputs(true);
//   const pushgn::NodeInputSchema schema = pushgn::node_input_schema(arch);  // object (15), pusher (2)
//   pushgn::Scene scene;
//   scene.objects.push_back({"box", {0.5, 0, 0.05}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
//   const pushgn::Push push{{1, 0, 0}, {0.47, 0, 0.065}};
//   pushgn::GraphBatch batch = pushgn::build_push_graphs(scene, {&push, 1}, pushgn::BoxFrames::given, {0.08, 0.03});
//   const std::vector<std::int32_t> node_graph(batch.total_nodes(), 0);  // one graph
//   std::vector<float> rows(batch.total_nodes() * schema.width());      // 1 x 17: the box, then 0.08, 0.03
//   pushgn::write_node_inputs(schema, {batch.nodes.data(), batch.pushers.data(), node_graph.data()},
//                             batch.total_nodes(), rows.data());
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "pushgn/graph.hpp"
#include "pushgn/model.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// One group of node input columns.
enum class NodeInputGroup : std::uint32_t {
  object = 0,    // the node's kNodeFeatures: position, rotation, size in the push frame (per node)
  pusher = 1,    // the pusher's width and depth, kPusherFeatures (per graph, the same on its every node)
  shape = 2,     // the shape one-hot, kShapeFeatures (per node)
  material = 3,  // ln friction, known, ln mass, known: kMaterialFeatures (per node)
};

// A group's width and name (the name as docs/model.md and `pushgn info` write it).
struct NodeInputGroupInfo {
  int width = 0;
  const char* name = "";
};

// The width and name of a group.
NodeInputGroupInfo node_input_group_info(NodeInputGroup group);

// The most groups one schema holds.
inline constexpr int kMaxNodeInputGroups = 4;

// The groups of a model's node input rows, in column order.
struct NodeInputSchema {
  std::array<NodeInputGroup, kMaxNodeInputGroups> groups{};
  int count = 0;

  // The total width of a row (the node encoder's input width).
  int width() const;
  // Whether the schema holds `group`.
  bool has(NodeInputGroup group) const;
};

// The schema of a model: its object features, then the pusher, shape and material groups it has (the
// weight descriptor's pusher_inputs, shape_inputs and material_inputs fields; docs/weight-format.md).
NodeInputSchema node_input_schema(const Architecture& arch);

// Where a run of nodes' input values come from; a group the schema lacks needs no source.
struct NodeInputSources {
  const float* objects = nullptr;            // [rows x kNodeFeatures]
  const float* pushers = nullptr;            // [graphs x kPusherFeatures], indexed by node_graph
  const std::int32_t* node_graph = nullptr;  // [rows]: each node's graph, relative to `pushers`
  const float* shapes = nullptr;             // [rows x kShapeFeatures]; null: every node a box
  const float* materials = nullptr;          // [rows x kMaterialFeatures]
};

// Writes the raw (not normalised) input rows of `rows` nodes, out[rows x schema.width()], row-major.
void write_node_inputs(const NodeInputSchema& schema, const NodeInputSources& sources, std::size_t rows, float* out);

}  // namespace pushgn
#pragma GCC visibility pop
