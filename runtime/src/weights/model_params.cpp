// Shape and value checks for ModelParams, shared by the loader and the writer.
#include <cmath>
#include <limits>
#include <string>

#include "weights/pgnw_layout.hpp"

namespace pushgn {

ModelParams ModelParams::shaped(const Architecture& arch) {
  arch.validate();
  ModelParams p;
  p.arch = arch;
  pgnw::size_for_architecture(p);
  for (auto& mlp : p.mlps) {
    for (LayerParams& l : mlp) std::fill(l.scale.begin(), l.scale.end(), 1.0f);
  }
  for (FeatureNorm* n : {&p.node_in, &p.edge_in, &p.node_out, &p.edge_out})
    std::fill(n->std.begin(), n->std.end(), 1.0f);
  return p;
}

void ModelParams::validate() const {
  arch.validate();
  // tensor_slots only reads through the pointers it returns.
  auto& self = const_cast<ModelParams&>(*this);
  for (int m = 0; m < kMlpCount; ++m) {
    const MlpSpec& spec = arch.mlps[m];
    if (mlps[m].size() != spec.layers.size()) {
      throw Error(std::string(mlp_name(static_cast<MlpId>(m))) + ": " + std::to_string(mlps[m].size()) +
                  " layers, architecture says " + std::to_string(spec.layers.size()));
    }
    int in = spec.input;
    for (std::size_t l = 0; l < spec.layers.size(); ++l) {
      const LayerParams& p = mlps[m][l];
      if (p.in != in || p.out != spec.layers[l] || p.sets != arch.norm_sets(static_cast<MlpId>(m))) {
        throw Error(std::string(mlp_name(static_cast<MlpId>(m))) + "." + std::to_string(l) +
                    ": layer dimensions do not match the architecture");
      }
      in = p.out;
    }
  }
  const bool calibrated = int8_calibrated();
  for (int m = 0; m < kMlpCount; ++m) {
    for (std::size_t l = 0; l < mlps[m].size(); ++l) {
      const LayerParams& p = mlps[m][l];
      const std::string name = std::string(mlp_name(static_cast<MlpId>(m))) + "." + std::to_string(l);
      const bool hidden = l + 1 < mlps[m].size();
      const std::size_t blocks = l == 0 ? arch.input_blocks(static_cast<MlpId>(m)).size() : 0;
      const auto sets = static_cast<std::size_t>(p.sets);
      const std::size_t want_out = calibrated && hidden ? sets : 0, want_in = calibrated ? sets * blocks : 0;
      if (p.out_clip.size() != want_out) {
        throw Error(
            name + ": " + std::to_string(p.out_clip.size()) + " int8 output clips, expected " +
            std::to_string(want_out) +
            (hidden ? " (a calibrated model has them on every hidden layer)" : " (only hidden layers have them)"));
      }
      if (p.in_clip.size() != want_in) {
        throw Error(name + ": " + std::to_string(p.in_clip.size()) + " int8 input clips, expected " +
                    std::to_string(want_in) +
                    (blocks > 0 ? " (a calibrated model has them per set and latent block)"
                                : " (only the first layers of core and decoder MLPs have them)"));
      }
    }
  }
  for (const pgnw::TensorSlot& slot : pgnw::tensor_slots(self)) {
    std::size_t want = 1;
    for (std::size_t d : slot.shape) want *= d;
    if (slot.data->size() != want) {
      throw Error("tensor " + slot.name + " holds " + std::to_string(slot.data->size()) +
                  " values, architecture needs " + std::to_string(want));
    }
    const bool is_std = slot.name.size() > 4 && slot.name.ends_with(".std");
    const bool is_clip = slot.name.ends_with("_clip");
    for (std::size_t i = 0; i < want; ++i) {
      const float x = (*slot.data)[i];
      if (!std::isfinite(x))
        throw Error("tensor " + slot.name + " has a non-finite value at index " + std::to_string(i));
      if (is_std && !(x > 0.0f))
        throw Error("tensor " + slot.name + " has a non-positive std at index " + std::to_string(i));
      if (is_clip && !(x >= std::numeric_limits<float>::min()))
        throw Error("tensor " + slot.name + " has a clip below the smallest normal float at index " +
                    std::to_string(i));
    }
  }
}

void ModelParams::clear_int8_calibration() {
  for (auto& mlp : mlps) {
    for (LayerParams& l : mlp) {
      l.out_clip.clear();
      l.in_clip.clear();
    }
  }
}

bool ModelParams::int8_calibrated() const {
  for (const auto& mlp : mlps) {
    for (const LayerParams& l : mlp) {
      if (!l.out_clip.empty() || !l.in_clip.empty()) return true;
    }
  }
  return false;
}

}  // namespace pushgn
