// Floating-point operations of the fast forward pass (2 per multiply-add of every layer
// product, elementwise work not counted), for benchmarks' GFLOP/s. The first core layers count
// as the executor runs them: W_s v and W_r v per node, W_u u per graph, W_e e per edge.
#pragma once

#include "pushgn/model.hpp"

namespace pushgn::detail {

// FLOPs of one forward pass over `nodes`, `edges` and `graphs`; the edge decoder only when
// `decode_edges`.
double forward_flops(const Architecture& arch, double nodes, double edges, double graphs, bool decode_edges);

}  // namespace pushgn::detail
