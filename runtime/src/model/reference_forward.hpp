// The plain forward pass: the oracle every optimised path is tested against.
#pragma once

#include <cstddef>
#include <functional>

#include "pushgn/model.hpp"

namespace pushgn::detail {

// Sees every layer's output (after its activation; input = false) and every MLP's input (layer 0,
// input = true) as the reference pass computes them: the MLP, the layer, the normalisation set,
// and rows x width values, row-major.
using LayerObserver = std::function<void(MlpId mlp, std::size_t layer, int set, bool input, const float* values,
                                         std::size_t rows, std::size_t width)>;

// Runs encode-process-decode on `batch` exactly as docs/model.md states, one readable step at
// a time; writes denormalised absolute features into `out`, showing each layer to `observe`.
void reference_forward(const ModelParams& params, const GraphBatch& batch, GraphPrediction& out,
                       const LayerObserver& observe = {});

}  // namespace pushgn::detail
