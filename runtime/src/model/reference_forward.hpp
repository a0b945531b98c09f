// The plain forward pass: the oracle every optimised path is tested against.
#pragma once

#include "pushgn/model.hpp"

namespace pushgn::detail {

// Runs encode-process-decode on `batch` exactly as docs/model.md states, one readable step at
// a time; writes denormalised absolute features into `out`.
void reference_forward(const ModelParams& params, const GraphBatch& batch, GraphPrediction& out);

}  // namespace pushgn::detail
