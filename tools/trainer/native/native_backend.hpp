// The native training backend: native::Network<float> on the GEMM micro-kernels (KernelDense),
// native::Adam, checkpoints in the .pgnc format (docs/checkpoint-format.md). Needs no LibTorch.
#pragma once

#include <memory>

#include "trainer/trainer.hpp"
#include "trainer/training_backend.hpp"

namespace pushgn::train {

// A native fp32 backend for `settings` (architecture, seed, threads, clipping) and `norm`.
std::unique_ptr<TrainingBackend> make_native_backend(const TrainSettings& settings, const Normalisation& norm);

}  // namespace pushgn::train
