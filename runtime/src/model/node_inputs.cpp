// Node input schemas (pushgn/node_inputs.hpp): the one place node input rows are concatenated.
#include "pushgn/node_inputs.hpp"

#include <algorithm>

#include "pushgn/model.hpp"

namespace pushgn {

NodeInputGroupInfo node_input_group_info(NodeInputGroup group) {
  switch (group) {
    case NodeInputGroup::object:
      return {kNodeFeatures, "object"};
    case NodeInputGroup::pusher:
      return {kPusherFeatures, "pusher"};
    case NodeInputGroup::shape:
      return {kShapeFeatures, "shape"};
    case NodeInputGroup::material:
      return {kMaterialFeatures, "material"};
  }
  throw Error("node inputs: unknown group " + std::to_string(static_cast<std::uint32_t>(group)));
}

int NodeInputSchema::width() const {
  int w = 0;
  for (int i = 0; i < count; ++i) w += node_input_group_info(groups[i]).width;
  return w;
}

bool NodeInputSchema::has(NodeInputGroup group) const {
  return std::find(groups.begin(), groups.begin() + count, group) != groups.begin() + count;
}

NodeInputSchema node_input_schema(const Architecture& arch) {
  NodeInputSchema s;
  s.groups[s.count++] = NodeInputGroup::object;
  if (arch.pusher_inputs) s.groups[s.count++] = NodeInputGroup::pusher;
  if (arch.shape_inputs) s.groups[s.count++] = NodeInputGroup::shape;
  if (arch.material_inputs) s.groups[s.count++] = NodeInputGroup::material;
  return s;
}

void write_node_inputs(const NodeInputSchema& schema, const NodeInputSources& sources, std::size_t rows, float* out) {
  const auto width = static_cast<std::size_t>(schema.width());
  std::size_t column = 0;
  for (int k = 0; k < schema.count; ++k) {
    const NodeInputGroup group = schema.groups[k];
    const auto w = static_cast<std::size_t>(node_input_group_info(group).width);
    switch (group) {
      case NodeInputGroup::object:
        for (std::size_t r = 0; r < rows; ++r) std::copy_n(sources.objects + r * w, w, out + r * width + column);
        break;
      case NodeInputGroup::pusher:
        for (std::size_t r = 0; r < rows; ++r)
          std::copy_n(sources.pushers + std::size_t(sources.node_graph[r]) * w, w, out + r * width + column);
        break;
      case NodeInputGroup::shape:
        for (std::size_t r = 0; r < rows; ++r) {
          float* o = out + r * width + column;
          if (sources.shapes) {
            std::copy_n(sources.shapes + r * w, w, o);
          } else {
            o[0] = 1.0f;  // a box
            std::fill_n(o + 1, w - 1, 0.0f);
          }
        }
        break;
      case NodeInputGroup::material:
        for (std::size_t r = 0; r < rows; ++r) std::copy_n(sources.materials + r * w, w, out + r * width + column);
        break;
    }
    column += w;
  }
}

}  // namespace pushgn
