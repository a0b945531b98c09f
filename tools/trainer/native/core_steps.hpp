// The process steps of the graph network in training mode (docs/model.md, "Wiring"): the walk of
// pushgn/wiring.hpp forward, keeping what the backward pass needs, and that backward pass.
// Private to the native backend; Network::train_step runs the encoders and decoders around it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pushgn/model.hpp"
#include "trainer/native/mlp_tape.hpp"

namespace pushgn::train::native {

// A batch's graph structure, as PushBatch holds it.
struct CoreGraph {
  std::size_t nodes = 0, edges = 0, graphs = 0;
  const std::int32_t *senders = nullptr, *receivers = nullptr;  // per edge
  const std::int32_t* node_graph = nullptr;                     // per node
  const std::int32_t* edge_graph = nullptr;                     // per edge
};

// The steps' activations and gradients, reused from batch to batch.
template <class T>
struct CoreSteps {
  // Latent states before each step and after the last: the caller sets step 0 (the encoders'
  // outputs and u = 0); core_forward writes the others.
  std::vector<Rows<T>> v, e, u;
  // Gradients of the latest state: the caller sets them (the decoders' input gradients, du = 0);
  // core_backward leaves the gradients of step 0's state (the encoders' outputs) in them.
  Rows<T> dv, de, du;
  std::vector<std::array<MlpTape<T>, 3>> core;  // per step, in kCoreUpdates order
  // Per step and update, the pooled input blocks (sums or means of this step's new latents), and
  // their gradients during the backward pass; other blocks leave theirs unused.
  std::vector<std::array<std::array<Rows<T>, 4>, 3>> pooled;
  std::array<std::array<Rows<T>, 4>, 3> dpooled;
  std::vector<T> in_degree, graph_nodes, graph_edges;  // mean aggregation: the counts divided by
  Rows<T> empty;                                       // the update of a set without rows (no edges)
};

// Sizes `steps` for `arch` and `graph` (state 0 left to the caller) and counts mean aggregation's
// divisors.
template <class T>
void core_prepare(const Architecture& arch, const CoreGraph& graph, CoreSteps<T>& steps);

// The process steps forward from state 0, in training mode (batch statistics, running statistics
// updated in `running`).
template <class T>
void core_forward(DenseOps<T>& ops, const Architecture& arch, const ParameterLayout& layout, const T* params,
                  T* running, const CoreGraph& graph, CoreSteps<T>& steps, Rows<T>& proj, std::vector<T>& partial);

// Their backward pass from the gradients in steps.dv, de, du; accumulates into `grads`.
template <class T>
void core_backward(DenseOps<T>& ops, const Architecture& arch, const ParameterLayout& layout, const T* params, T* grads,
                   const CoreGraph& graph, CoreSteps<T>& steps, Rows<T>& scratch, std::vector<T>& partial);

}  // namespace pushgn::train::native
