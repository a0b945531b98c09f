// One MLP application in training mode and its backward pass (the tape in between). Private to
// the native backend; network.hpp describes the parameter layout the slots point into.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "trainer/native/dense_ops.hpp"
#include "trainer/native/network.hpp"
#include "trainer/native/rows.hpp"

namespace pushgn::train::native {

// What the backward pass needs of one layer application.
template <class T>
struct LayerTape {
  Rows<T> xhat;         // batch-normalised pre-activations (batch-normed layers only)
  Rows<T> act;          // the layer's output
  Rows<T> grad;         // gradient of the loss with respect to act (then reused for the pre-activation)
  std::vector<T> istd;  // 1 / sqrt(batch variance + eps) per column
  // Per-column batch-norm sums and factors, kept here so that a warm step allocates nothing.
  std::vector<double> sum_a, sum_b;
  std::vector<T> k, mean_a, mean_b;
};

template <class T>
struct MlpTape {
  std::vector<LayerTape<T>> layers;
  std::size_t rows = 0;
  const Rows<T>& output() const { return layers.back().act; }
  Rows<T>& output_grad() { return layers.back().grad; }
};

// One block of a first layer's input: the rows of x times columns [col, col + x.cols) of the
// weight, taken row for row or gathered by `index` (output row -> row of x).
template <class T>
struct InputBlock {
  const Rows<T>* x = nullptr;
  const std::int32_t* index = nullptr;
  Rows<T>* dx = nullptr;  // where the block's input gradient accumulates; null: not needed
};

// Applies one MLP in training mode with normalisation set `set`; its first layer reads `blocks`.
template <class T>
void mlp_forward(DenseOps<T>& ops, const std::vector<LayerSlots>& slots, const T* params, T* running, int set,
                 std::span<const InputBlock<T>> blocks, std::size_t rows, MlpTape<T>& tape, Rows<T>& proj,
                 std::vector<T>& partial);

// Backward through one MLP application: expects tape.output_grad() to hold the gradient of the
// loss with respect to the MLP's output; accumulates parameter gradients into `grads` and the
// input gradients into the blocks' dx.
template <class T>
void mlp_backward(DenseOps<T>& ops, const std::vector<LayerSlots>& slots, const T* params, T* grads, int set,
                  std::span<const InputBlock<T>> blocks, MlpTape<T>& tape, Rows<T>& scratch, std::vector<T>& partial);

}  // namespace pushgn::train::native
