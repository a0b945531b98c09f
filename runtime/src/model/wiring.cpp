// The wiring's widths and columns (pushgn/wiring.hpp).
#include "pushgn/wiring.hpp"

#include <string>

namespace pushgn {

int latent_width(const Architecture& arch, LatentSet s) {
  switch (s) {
    case LatentSet::edge:
      return arch.edge_latent;
    case LatentSet::node:
      return arch.node_latent;
    case LatentSet::global:
      return arch.global_latent;
  }
  throw Error("wiring: unknown latent set");
}

const CoreUpdate& core_update(MlpId mlp) {
  for (const CoreUpdate& c : kCoreUpdates) {
    if (c.mlp == mlp) return c;
  }
  throw Error(std::string("wiring: ") + mlp_name(mlp) + " is not a core MLP");
}

int block_column(const Architecture& arch, const CoreUpdate& c, int b) {
  int column = 0;
  for (int i = 0; i < b; ++i) column += latent_width(arch, c.blocks[i].source);
  return column;
}

int core_input_width(const Architecture& arch, MlpId mlp) {
  const CoreUpdate& c = core_update(mlp);
  return block_column(arch, c, c.block_count);
}

}  // namespace pushgn
