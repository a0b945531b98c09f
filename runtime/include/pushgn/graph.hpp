// Scenes as graphs: one directed graph per (scene, push), batched without padding; complete, or
// with a model's edge rule only the edges between objects within its radius or driven by the
// pusher (docs/model.md, "Interaction graph").
//
// Node features (15, push frame): [t(3), R row-major(9), s(3)], of each box as given or in its
// canonical frame (docs/model.md, "Canonical box frames"); of a cylinder [t, a a^T, (2r, 2r, h)]
// with a its axis (docs/model.md, "Shape inputs"). Per node too: the shape one-hot and the
// material columns (docs/model.md, "Material inputs"), read by models that have those inputs.
// Edge features (3, push frame): t_receiver - t_sender.
// Edge order inside a graph of N nodes is receiver-major: for receiver r = 0..N-1, senders
// s = 0..N-1 with s != r, ascending (an edge rule keeps this order for the edges it keeps). The
// incoming edges of a node are therefore one contiguous run (in a complete graph local node r's
// are [r*(N-1), (r+1)*(N-1))), which makes the receiver sum a segmented reduction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "pushgn/geometry.hpp"
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

inline constexpr int kNodeFeatures = 15;
inline constexpr int kEdgeFeatures = 3;
// The features a mirrored push frame negates (geometry.hpp, kMirroredRotationEntries): position y
// and those rotation entries of a node (position 0-2, rotation 3-11), y of an edge.
inline constexpr int kMirroredNodeFeatures[] = {kMirroredPositionEntry, 3 + kMirroredRotationEntries[0],
                                                3 + kMirroredRotationEntries[1], 3 + kMirroredRotationEntries[2],
                                                3 + kMirroredRotationEntries[3]};
inline constexpr int kMirroredEdgeFeatures[] = {kMirroredPositionEntry};
// Per-graph pusher features of a model with pusher inputs: width, depth (docs/model.md, "Pusher inputs").
inline constexpr int kPusherFeatures = 2;
// Per-node shape one-hot (box, cylinder) and material columns (ln friction, friction known, ln mass,
// mass known) of models with shape or material inputs (docs/model.md, "Node inputs").
inline constexpr int kShapeFeatures = 2;
inline constexpr int kMaterialFeatures = 4;
// The most objects a scene graph may have: a complete graph of N objects has N(N-1) edges, so the
// work and memory of one push grow with N^2 (a table holds tens of boxes; the models saw <= 10).
inline constexpr int kMaxObjects = 256;
// The largest edge-rule radius, in millimetres (10 m: beyond any table).
inline constexpr int kMaxEdgeRadiusMm = 10000;

// A model's input convention for box rotations and sizes (weight-file descriptor field).
enum class BoxFrames : std::uint32_t {
  given = 0,      // as the caller described each box
  canonical = 1,  // each box relabelled to its canonical frame in the push frame
};

// Graphs of different sizes packed back to back (struct of arrays).
struct GraphBatch {
  std::vector<std::int32_t> node_offset{0};  // [graphs + 1]; graph g owns nodes [off[g], off[g+1])
  std::vector<std::int32_t> edge_offset{0};  // [graphs + 1]; graph g owns edges [off[g], off[g+1])
  std::vector<float> nodes;                  // [total nodes x kNodeFeatures]
  std::vector<float> edges;                  // [total edges x kEdgeFeatures]
  std::vector<std::int32_t> senders;         // [total edges]; batch-global node index
  std::vector<std::int32_t> receivers;       // [total edges]; batch-global node index
  std::vector<AxisMap> node_axes;            // [total nodes]; the relabelling behind each node's features
  std::vector<float> pushers;                // [graphs x kPusherFeatures]; the pusher's width, depth (m);
                                             // read (and required) only by models with pusher inputs
  std::vector<float> shapes;                 // [total nodes x kShapeFeatures]; empty: every node a box
  std::vector<float> materials;              // [total nodes x kMaterialFeatures]; read (and required) only by
                                             // models with material inputs

  int graphs() const { return static_cast<int>(node_offset.size()) - 1; }
  int total_nodes() const { return node_offset.back(); }
  int total_edges() const { return edge_offset.back(); }
  // Empties the batch, keeping capacity.
  void clear();
};

// Writes the 15 node features of a frame-local object (a cylinder: its axis block a a^T).
void object_features(const Object& local, float out[kNodeFeatures]);

// Reads a box back from 15 node features; the rotation is projected to the nearest proper rotation.
Object object_from_features(const float features[kNodeFeatures]);

// The axis line of a cylinder's 15 node features: the principal eigenvector of the symmetrised
// 3 x 3 block, signed to point within 90 degrees of `near` (docs/model.md, "Shape inputs").
Vec3 cylinder_axis_from_features(const float features[kNodeFeatures], const Vec3& near);

// Writes an object's shape one-hot.
void shape_features(const Object& o, float out[kShapeFeatures]);

// Writes an object's material columns; an unknown value gets its prior (docs/model.md, "Material inputs").
void material_features(const Object& o, float out[kMaterialFeatures]);

// Appends the graph of `world_scene` seen in the push frame of `push` by `pusher`, each box as given
// or in its canonical frame; complete, or with `edge_radius` > 0 (metres, a model's
// Architecture::edge_radius_mm / 1000) the edge rule's edges. Throws Error on an invalid push,
// pusher or radius, an empty scene or one of over kMaxObjects.
void append_push_graph(GraphBatch& batch, const Scene& world_scene, const Push& push,
                       BoxFrames frames = BoxFrames::given, const Pusher& pusher = {}, double edge_radius = 0);

// The scene after a push as graph `graph` of `before` saw it: every object relabelled as there and
// the same edges (training targets). Throws Error unless that graph has the scene's object count.
void append_push_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, const GraphBatch& before,
                       int graph, const Pusher& pusher = {});

// A radius of `metres` in whole millimetres, as a model stores its edge rule (Architecture::
// edge_radius_mm). Throws Error, naming `what`, unless it is in [0, 10] m in whole millimetres.
int edge_radius_mm(double metres, const char* what);

// One graph per push, all of the same scene and pusher.
GraphBatch build_push_graphs(const Scene& world_scene, std::span<const Push> pushes,
                             BoxFrames frames = BoxFrames::given, const Pusher& pusher = {}, double edge_radius = 0);

}  // namespace pushgn
#pragma GCC visibility pop
