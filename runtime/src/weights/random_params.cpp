// Deterministic random parameters. std::uniform_real_distribution is implementation-defined,
// so values are mapped from mt19937_64 (fully specified) by hand.
#include <cmath>
#include <random>

#include "pushgn/model.hpp"
#include "pushgn/random_bits.hpp"

namespace pushgn {
namespace {

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : rng_(seed) {}
  float operator()(float lo, float hi) {
    const double unit = unit_double(rng_());
    return static_cast<float>(lo + (hi - lo) * unit);
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace

ModelParams ModelParams::random(const Architecture& arch, std::uint64_t seed) {
  ModelParams p = shaped(arch);
  Uniform u(seed);
  for (auto& mlp : p.mlps) {
    for (LayerParams& l : mlp) {
      // He-style bound, halved so ten residual steps keep activations of order one.
      const float bound = 0.5f * std::sqrt(6.0f / static_cast<float>(l.in));
      for (float& w : l.weight) w = u(-bound, bound);
      for (float& s : l.scale) s = u(0.8f, 1.2f);
      for (float& s : l.shift) s = u(-0.1f, 0.1f);
    }
  }
  for (FeatureNorm* n : {&p.node_in, &p.edge_in, &p.node_out, &p.edge_out}) {
    for (float& m : n->mean) m = u(-0.1f, 0.1f);
    for (float& s : n->std) s = u(0.5f, 1.5f);
  }
  p.metadata_json = R"({"trained":false,"random_seed":)" + std::to_string(seed) + "}";
  return p;
}

}  // namespace pushgn
