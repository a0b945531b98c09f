// Where each LibTorch parameter of GraphNetwork sits in native::Network's flat array: the bridge
// the native-vs-LibTorch tests copy weights across.
#pragma once

#include <map>
#include <string>

#include "trainer/native/network.hpp"
#include "trainer/torch_model.hpp"

namespace pushgn::train::native {

// Torch parameter tensors by name.
inline std::map<std::string, torch::Tensor> torch_parameters(GraphNetwork& net) {
  std::map<std::string, torch::Tensor> out;
  for (const auto& item : net->named_parameters()) out[item.key()] = item.value();
  return out;
}

inline std::string module_name(int m) {
  std::string name = mlp_name(static_cast<MlpId>(m));
  for (char& c : name) c = c == '.' ? '_' : c;
  return name;
}

// Calls f(name, torch tensor, offset of its first value in the native parameters) for every
// parameter array.
template <class T, class F>
void for_each_parameter(const Network<T>& net, GraphNetwork& torch_net, F f) {
  std::map<std::string, torch::Tensor> params = torch_parameters(torch_net);
  for (int m = 0; m < kMlpCount; ++m) {
    const auto& layers = net.layers(static_cast<MlpId>(m));
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const LayerSlots& s = layers[l];
      const std::string prefix = module_name(m) + ".linear" + std::to_string(l);
      f(prefix + ".weight", params.at(prefix + ".weight"), s.weight);
      f(prefix + ".bias", params.at(prefix + ".bias"), s.bias);
      if (!s.batch_norm) continue;
      for (int set = 0; set < s.sets; ++set) {
        const std::string norm = module_name(m) + ".norm" + std::to_string(l) + "_" + std::to_string(set);
        f(norm + ".weight", params.at(norm + ".weight"), s.gamma + std::size_t(set) * s.out);
        f(norm + ".bias", params.at(norm + ".bias"), s.beta + std::size_t(set) * s.out);
      }
    }
  }
}

}  // namespace pushgn::train::native
