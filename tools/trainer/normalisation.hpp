// The four feature normalisations of a model (docs/model.md), shared by both training backends.
#pragma once

#include "pushgn/model.hpp"

namespace pushgn::train {

// Inputs and targets of nodes and edges, as in ModelParams.
struct Normalisation {
  FeatureNorm node_in, edge_in, node_out, edge_out;
};

}  // namespace pushgn::train
