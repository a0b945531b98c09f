// The pushes of one split as graphs, built once and kept in compact arrays for batching.
#pragma once

#include <cstdint>
#include <span>

#include "pushgn/graph.hpp"
#include "pushgn/node_inputs.hpp"
#include "pushgn/types.hpp"
#include "trainer/normalisation.hpp"
#include "trainer/push_batch.hpp"

namespace pushgn::train {

// Mirrors graph features in place across the push frame's x-z plane (the vertical plane through
// the push line): y -> -y for positions and relative positions, R -> M R M with M = diag(1, -1, 1)
// for rotations (still proper rotations; a box is its own mirror image). The mirrored push is as
// valid a push as the original: physics, pusher and box shapes are mirror-symmetric.
void mirror_push_features(std::span<float> nodes, std::span<float> edges);

// The graphs before the push of a batch as the runtime takes them (Predictor::predict_graphs);
// node_axes are left empty (predict_graphs does not read them).
GraphBatch to_graph_batch(const PushBatch& batch);

// Hiding known material from the network in training (docs/model.md, "Material inputs"): each known
// value of each object of each push is replaced by its prior with probability `probability`, drawn
// from a hash of (seed, push, object, quantity), so a batch's inputs depend on nothing else.
struct MaterialDropout {
  double probability = 0;
  std::uint64_t seed = 0;
};

// Pushes stored back to back: for each push the graph of the scene before and of the scene after,
// both built by append_push_graph with the same push (same frame, the edges of the scene before in
// the same order, and each box relabelled as it was before the push).
class PushGraphs {
 public:
  // Graphs with boxes as given or in their canonical frames (the model's input convention),
  // complete or with the edge rule of radius `edge_radius` m (Architecture::edge_radius_mm / 1000).
  explicit PushGraphs(BoxFrames frames = BoxFrames::given, double edge_radius = 0)
      : frames_(frames), edge_radius_(edge_radius) {}
  // Adds one push record made by `pusher`. Throws Error if before and after differ in object count.
  void add(const PushRecord& record, const Pusher& pusher = {});
  // Number of pushes.
  std::int64_t size() const { return before_.graphs(); }
  // Edges of all pushes' graphs (before the push).
  std::int64_t edges() const { return before_.total_edges(); }
  // Objects of push i.
  int objects(std::int64_t i) const { return before_.node_offset[i + 1] - before_.node_offset[i]; }
  // The pushes `indices`, in that order, as one batch; where `mirror` (empty, or one flag per
  // index) is set, the push is mirrored as by mirror_push_features; material hidden by `dropout`.
  PushBatch batch(std::span<const std::int64_t> indices, std::span<const std::uint8_t> mirror = {},
                  const MaterialDropout& dropout = {}) const;
  // Pushes [first, first + count) as one batch.
  PushBatch range(std::int64_t first, std::int64_t count) const;
  // CRC-32 over the stored features of all pushes (the data checksum of a training run).
  std::uint32_t checksum() const;
  // Feature normalisation from these pushes: inputs (node_in: the rows of `schema`, as the model
  // reads them, material told) and targets (after - before in delta mode); features without
  // variance get std 1, the others a std of at least `min_std`.
  Normalisation normalisation(OutputMode output, double min_std,
                              const NodeInputSchema& schema = node_input_schema(Architecture{})) const;

 private:
  BoxFrames frames_;
  double edge_radius_;
  GraphBatch before_;
  std::vector<float> after_nodes_, after_edges_;
  std::vector<float> prior_materials_;  // [nodes x kMaterialFeatures]: each node's material columns, unknown
  GraphBatch scratch_;
};

}  // namespace pushgn::train
