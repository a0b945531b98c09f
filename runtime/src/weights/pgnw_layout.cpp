// File order and shapes of the .pgnw tensors.
#include "weights/pgnw_layout.hpp"

namespace pushgn::pgnw {
namespace {

std::size_t product(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  return n;
}

void add_norm(std::vector<TensorSlot>& slots, const std::string& name, FeatureNorm& norm, int width) {
  const auto w = static_cast<std::size_t>(width);
  slots.push_back({"norm." + name + ".mean", {w}, &norm.mean});
  slots.push_back({"norm." + name + ".std", {w}, &norm.std});
}

}  // namespace

std::vector<TensorSlot> tensor_slots(ModelParams& params) {
  const Architecture& a = params.arch;
  std::vector<TensorSlot> slots;
  for (int m = 0; m < kMlpCount; ++m) {
    const MlpSpec& spec = a.mlps[m];
    auto& layers = params.mlps[m];
    if (layers.size() != spec.layers.size()) {
      throw Error(std::string(mlp_name(static_cast<MlpId>(m))) + " has " + std::to_string(layers.size()) +
                  " layers, architecture says " + std::to_string(spec.layers.size()));
    }
    auto in = static_cast<std::size_t>(spec.input);
    const auto sets = static_cast<std::size_t>(a.norm_sets(static_cast<MlpId>(m)));
    for (std::size_t l = 0; l < spec.layers.size(); ++l) {
      const auto out = static_cast<std::size_t>(spec.layers[l]);
      LayerParams& p = layers[l];
      const std::string base = std::string(mlp_name(static_cast<MlpId>(m))) + "." + std::to_string(l) + ".";
      slots.push_back({base + "weight", {out, in}, &p.weight});
      slots.push_back({base + "scale", {sets, out}, &p.scale});
      slots.push_back({base + "shift", {sets, out}, &p.shift});
      in = out;
    }
  }
  add_norm(slots, "node_in", params.node_in, a.node_in);
  add_norm(slots, "edge_in", params.edge_in, a.edge_in);
  add_norm(slots, "node_out", params.node_out, a.node_out);
  add_norm(slots, "edge_out", params.edge_out, a.edge_out);
  return slots;
}

void size_for_architecture(ModelParams& params) {
  const Architecture& a = params.arch;
  for (int m = 0; m < kMlpCount; ++m) {
    const MlpSpec& spec = a.mlps[m];
    params.mlps[m].resize(spec.layers.size());
    int in = spec.input;
    for (std::size_t l = 0; l < spec.layers.size(); ++l) {
      LayerParams& p = params.mlps[m][l];
      p.in = in;
      p.out = spec.layers[l];
      p.sets = a.norm_sets(static_cast<MlpId>(m));
      in = p.out;
    }
  }
  for (TensorSlot& slot : tensor_slots(params)) slot.data->resize(product(slot.shape));
}

}  // namespace pushgn::pgnw
