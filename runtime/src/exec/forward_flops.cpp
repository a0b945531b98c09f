// FLOP count of the fast forward pass (see forward_flops.hpp).
#include "exec/forward_flops.hpp"

namespace pushgn::detail {
namespace {

// Multiply-adds of an MLP's layers after the first, and of the first with `first_in` inputs.
double mlp_macs(const MlpSpec& s, int first_in) {
  double macs = 0, in = first_in;
  for (int w : s.layers) {
    macs += in * w;
    in = w;
  }
  return macs;
}

}  // namespace

double forward_flops(const Architecture& a, double nodes, double edges, double graphs, bool decode_edges) {
  const MlpSpec& ce = a.mlps[kCoreEdge];
  const MlpSpec& cn = a.mlps[kCoreNode];
  const double v = a.node_latent, u = a.global_latent;
  const double h_edge = ce.layers[0], h_node = cn.layers[0];
  const double per_step = edges * mlp_macs(ce, a.edge_latent) + nodes * 2 * v * h_edge + graphs * u * h_edge +
                          nodes * mlp_macs(cn, a.node_latent + a.edge_latent) + graphs * u * h_node +
                          graphs * mlp_macs(a.mlps[kCoreGlobal], a.mlps[kCoreGlobal].input);
  const double macs =
      nodes * (mlp_macs(a.mlps[kEncoderNode], a.node_in) + mlp_macs(a.mlps[kDecoderNode], a.node_latent)) +
      edges * mlp_macs(a.mlps[kEncoderEdge], a.edge_in) +
      (decode_edges ? edges * mlp_macs(a.mlps[kDecoderEdge], a.edge_latent) : 0.0) + a.steps * per_step;
  return 2 * macs;
}

}  // namespace pushgn::detail
