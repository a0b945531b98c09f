// The LibTorch training backend: the torch module of torch_model.hpp, autograd, torch.optim.Adam
// and torch::nn::utils::clip_grad_norm_, checkpoints as LibTorch archives (checkpoint.pt). It is
// the oracle the native backend is tested against.
#pragma once

#include <memory>

#include "trainer/trainer.hpp"
#include "trainer/training_backend.hpp"

namespace pushgn::train {

// A LibTorch backend for `settings` (architecture, seed, threads, clipping) and `norm`.
std::unique_ptr<TrainingBackend> make_torch_backend(const TrainSettings& settings, const Normalisation& norm);

}  // namespace pushgn::train
