// The four feature normalisations of a model (docs/model.md) and the loss columns, shared by
// both training backends.
#pragma once

#include "pushgn/model.hpp"

namespace pushgn::train {

// Node features the loss compares (docs/model.md): all but the box size, which a push never changes.
inline constexpr int kLossNodeFeatures = kNodeFeatures - 3;

// Inputs and targets of nodes and edges, as in ModelParams.
struct Normalisation {
  FeatureNorm node_in, edge_in, node_out, edge_out;
};

}  // namespace pushgn::train
