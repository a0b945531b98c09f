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
    graphs.add(record, pushers ? Pusher{width(rng), depth(rng)} : Pusher{});
  }
  if (norm != nullptr) {
    Architecture arch;
    arch.set_pusher_inputs(pushers);
    *norm = graphs.normalisation(OutputMode::delta, 1e-3, node_input_schema(arch));
  }
  return graphs.range(0, graphs.size());
}

// Makes every third node of `batch` a cylinder and gives the nodes told, partly told and unknown
// material columns (random values), and `norm` the normalisation of those six node input columns:
// a batch for a model with shape and material inputs.
inline void add_shapes_and_material(train::PushBatch& batch, train::Normalisation& norm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> value(-1.5f, 1.5f);
  for (std::int32_t i = 0; i < batch.total_nodes(); ++i) {
    const bool cylinder = i % 3 == 1;
    batch.shapes[std::size_t(i) * kShapeFeatures] = cylinder ? 0.0f : 1.0f;
    batch.shapes[std::size_t(i) * kShapeFeatures + 1] = cylinder ? 1.0f : 0.0f;
    float* m = &batch.materials[std::size_t(i) * kMaterialFeatures];
    m[0] = value(rng), m[1] = float(i % 2), m[2] = value(rng), m[3] = float(i % 4 < 2);
  }
  for (int c = 0; c < kShapeFeatures + kMaterialFeatures; ++c) {
    norm.node_in.mean.push_back(0.1f * float(c));
    norm.node_in.std.push_back(0.5f + 0.1f * float(c));
  }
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
