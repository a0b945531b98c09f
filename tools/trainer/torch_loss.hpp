// SquaredErrorLoss (loss.hpp) on tensors, for autograd: the torch trainer's loss.
#pragma once

#include <torch/torch.h>

#include "trainer/loss.hpp"
#include "trainer/torch_model.hpp"

namespace pushgn::train {

// The loss of normalised outputs `y` against normalised targets `target`.
inline torch::Tensor loss_of(const NetworkOutput& y, const NetworkOutput& target) {
  torch::Tensor loss =
      torch::mse_loss(y.nodes.narrow(1, 0, kLossNodeFeatures), target.nodes.narrow(1, 0, kLossNodeFeatures));
  if (y.edges.size(0) > 0) loss = loss + torch::mse_loss(y.edges, target.edges);
  return loss;
}

}  // namespace pushgn::train
