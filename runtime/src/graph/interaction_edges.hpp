// The edge rule of a model's interaction graph (docs/model.md, "Interaction graph"): objects whose
// footprints lie within r of each other, and every pair of objects the pusher can drive, are
// joined; the other pairs of a complete graph are left out.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "pushgn/graph.hpp"
#include "pushgn/shape.hpp"
#include "pushgn/types.hpp"

namespace pushgn {

// A scene's pairs of objects whose footprints are within a radius of each other, as sorted
// neighbour lists. Footprint gaps survive a rigid motion, so the pairs of a scene serve every push
// of it: built once per scene, read per push. Keeps its buffers between builds.
class NearPairs {
 public:
  // Finds the pairs of `scene` within `radius` m through a uniform grid over the footprints'
  // bounding boxes (cell side: radius plus the largest box side, so two objects within the radius
  // lie in neighbouring cells), each candidate checked with footprint_gap.
  void build(const Scene& scene, double radius);
  // The objects within the radius of object i, ascending.
  std::span<const std::int32_t> neighbours(int i) const {
    return {list_.data() + offset_[i], static_cast<std::size_t>(offset_[i + 1] - offset_[i])};
  }
  // The number of objects of the scene built from.
  int objects() const { return static_cast<int>(offset_.size()) - 1; }

 private:
  std::vector<std::int32_t> offset_{0}, list_;
  std::vector<Footprint> footprints_;
  std::vector<std::array<double, 4>> bounds_;                   // min x, min y, max x, max y
  std::vector<std::pair<std::int64_t, std::int32_t>> by_cell_;  // (cell key, object), sorted
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs_;    // (i, j), both directions
};

// Per-push scratch of the rule: the objects' footprints in the push frame and the seeds.
struct RuleScratch {
  std::vector<Footprint> local;
  std::vector<std::uint8_t> seed;   // [objects] 1 = seed
  std::vector<std::int32_t> seeds;  // the seeds, ascending
};

// How the edges of an appended graph are chosen (graph_batch.cpp's one builder).
struct GraphEdges {
  double radius = 0;                      // > 0: the edge rule with this radius (m); 0: complete
  const NearPairs* near = nullptr;        // the scene's pairs within `radius` (nullptr: found here)
  RuleScratch* scratch = nullptr;         // reused buffers (nullptr: local ones)
  const GraphBatch* copy_from = nullptr;  // non-null: the edges of graph `copy_graph` of this batch
  int copy_graph = -1;
};

// The one graph builder behind every append_push_graph: the graph of `world_scene` in the push
// frame, objects relabelled by `axes` (one per object) or, when empty, per `frames`; its edges per
// `edges`. The mirror copy of a push and a trainer's after-push graph copy the edges of the graph
// they belong to, so a graph pair never differs in edges at a borderline gap.
void append_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, BoxFrames frames,
                  std::span<const AxisMap> axes, const Pusher& pusher, const GraphEdges& edges);

// Marks the seeds of a push (1 in `seed`, one entry per object): the target, the object whose
// footprint contains the push endpoint (the nearest to it if none does), and every object whose
// footprint meets the pusher's corridor. `local` are the objects' footprints in the push frame.
void mark_push_seeds(std::span<const Footprint> local, const Pusher& pusher, std::vector<std::uint8_t>& seed);

// Calls emit(receiver, sender) for every directed edge of the rule, receiver-major with senders
// ascending (the complete graph's order restricted to the rule's edges).
template <class Emit>
void for_each_rule_edge(const NearPairs& near, std::span<const std::uint8_t> seed, std::span<const std::int32_t> seeds,
                        Emit&& emit) {
  const int n = near.objects();
  for (int r = 0; r < n; ++r) {
    // Merge the receiver's near objects with the seeds (when it is a seed itself), without r.
    const std::span<const std::int32_t> a = near.neighbours(r);
    const std::span<const std::int32_t> b = seed[r] ? seeds : std::span<const std::int32_t>{};
    std::size_t i = 0, j = 0;
    while (i < a.size() || j < b.size()) {
      std::int32_t s;
      if (j == b.size() || (i < a.size() && a[i] < b[j])) {
        s = a[i++];
      } else if (i == a.size() || b[j] < a[i]) {
        s = b[j++];
      } else {
        s = a[i++];
        ++j;
      }
      if (s != r) emit(r, s);
    }
  }
}

}  // namespace pushgn
