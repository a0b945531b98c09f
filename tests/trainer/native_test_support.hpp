// Batches and architectures for the native trainer's tests.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "pushgn/model.hpp"
#include "trainer/push_graphs.hpp"
#include "trainer/synthetic_pushes.hpp"

namespace pushgn::test {

// A batch of pushes with the given object counts (one push each), boxes in canonical frames.
// With `pushers`, each push gets a random pusher of general-v2's ranges and the normalisation
// the pusher columns of a model with pusher inputs.
inline train::PushBatch native_batch(const std::vector<int>& objects, std::uint64_t seed,
                                     train::Normalisation* norm = nullptr, bool pushers = false) {
  std::mt19937_64 rng(seed);
  train::PushGraphs graphs(BoxFrames::canonical);
  std::uniform_real_distribution<double> width(0.06, 0.10), depth(0.02, 0.05);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const PushRecord record = synthetic_push(objects[i], static_cast<long long>(i), rng);
    graphs.add(record, pushers ? PusherSize{width(rng), depth(rng)} : PusherSize{});
  }
  if (norm != nullptr) {
    Architecture arch;
    arch.set_pusher_inputs(pushers);
    *norm = graphs.normalisation(OutputMode::delta, 1e-3, node_input_schema(arch));
  }
  return graphs.range(0, graphs.size());
}

// A network a few units wide with 3 process steps and batch norm: cheap enough for finite
// differences over every parameter.
inline Architecture tiny_architecture() {
  Architecture a = Architecture::paper();
  a.node_latent = 4;
  a.edge_latent = 3;
  a.global_latent = 2;
  a.steps = 3;
  const int v = a.node_latent, e = a.edge_latent, u = a.global_latent;
  a.mlps[kEncoderNode] = {a.node_in, {5, v}, true};
  a.mlps[kEncoderEdge] = {a.edge_in, {5, e}, true};
  a.mlps[kCoreEdge] = {e + 2 * v + u, {6, e}, false};
  a.mlps[kCoreNode] = {v + e + u, {6, 5, v}, false};
  a.mlps[kCoreGlobal] = {u + v + e, {5, u}, false};
  a.mlps[kDecoderNode] = {v, {5, a.node_out}, false};
  a.mlps[kDecoderEdge] = {e, {5, a.edge_out}, false};
  return a;
}

// The largest |x| of a range.
template <class Range>
double max_abs(const Range& r) {
  double m = 0;
  for (auto x : r) m = std::max(m, std::abs(static_cast<double>(x)));
  return m;
}

}  // namespace pushgn::test
