// Building directed graphs in the push frame, complete or by a model's edge rule (layout documented
// in pushgn/graph.hpp; the rule in graph/interaction_edges.hpp).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "graph/interaction_edges.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/shape.hpp"

namespace pushgn {

void GraphBatch::clear() {
  node_offset.assign(1, 0);
  edge_offset.assign(1, 0);
  nodes.clear();
  edges.clear();
  senders.clear();
  receivers.clear();
  node_axes.clear();
  pushers.clear();
  shapes.clear();
  materials.clear();
}

void object_features(const Object& local, float out[kNodeFeatures]) {
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(local.position[i]);
  switch (local.shape) {
    case ShapeKind::box:
      for (int i = 0; i < 9; ++i) out[3 + i] = static_cast<float>(local.rotation[i]);
      break;
    case ShapeKind::cylinder: {
      // The axis line, a a^T: the same for -a and for every spin about a (docs/model.md, "Shape inputs").
      const Vec3 a{local.rotation[2], local.rotation[5], local.rotation[8]};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out[3 + 3 * i + j] = static_cast<float>(a[i] * a[j]);
      break;
    }
  }
  for (int i = 0; i < 3; ++i) out[12 + i] = static_cast<float>(local.size[i]);
}

Vec3 cylinder_axis_from_features(const float f[kNodeFeatures], const Vec3& near) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = 0.5 * (double(f[3 + 3 * i + j]) + double(f[3 + 3 * j + i]));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m);
  Eigen::Vector3d a = solver.eigenvectors().col(2);   // eigenvalues ascending: the largest last
  if (!a.allFinite() || a.norm() < 0.5) return near;  // a degenerate block says nothing new
  a.normalize();
  if (a.dot(Eigen::Vector3d(near[0], near[1], near[2])) < 0) a = -a;
  return {a[0], a[1], a[2]};
}

void shape_features(const Object& o, float out[kShapeFeatures]) {
  out[0] = o.shape == ShapeKind::box ? 1.0f : 0.0f;
  out[1] = o.shape == ShapeKind::cylinder ? 1.0f : 0.0f;
}

void material_features(const Object& o, float out[kMaterialFeatures]) {
  // The priors of the v4 data spec's log-uniform laws (docs/model.md, "Material inputs").
  const double prior_ln_friction = 0.5 * (std::log(0.2) + std::log(1.0));
  const double prior_ln_density = 0.5 * (std::log(100.0) + std::log(3000.0));
  out[0] = static_cast<float>(o.friction ? std::log(*o.friction) : prior_ln_friction);
  out[1] = o.friction ? 1.0f : 0.0f;
  out[2] = static_cast<float>(o.mass ? std::log(*o.mass) : std::log(volume(o)) + prior_ln_density);
  out[3] = o.mass ? 1.0f : 0.0f;
}

Object object_from_features(const float f[kNodeFeatures]) {
  Object o;
  Mat3 r;
  for (int i = 0; i < 3; ++i) o.position[i] = f[i];
  for (int i = 0; i < 9; ++i) r[i] = f[3 + i];
  for (int i = 0; i < 3; ++i) o.size[i] = f[12 + i];
  o.rotation = nearest_rotation(r);
  return o;
}

void append_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, BoxFrames frames,
                  std::span<const AxisMap> axes, const Pusher& pusher, const GraphEdges& rule) {
  validate_pusher(pusher, "graph: pusher");
  const std::size_t count = world_scene.objects.size();
  if (count == 0) throw Error("graph: scene has no objects");
  if (count > static_cast<std::size_t>(kMaxObjects)) {
    throw Error("graph: scene has " + std::to_string(count) + " objects, more than the " + std::to_string(kMaxObjects) +
                " a graph may have (its edges grow with the square)");
  }
  const int n = static_cast<int>(count);
  if (rule.copy_from) {
    const GraphBatch& from = *rule.copy_from;
    if (rule.copy_graph < 0 || rule.copy_graph >= from.graphs() ||
        from.node_offset[rule.copy_graph + 1] - from.node_offset[rule.copy_graph] != n) {
      throw Error("graph: edges copied from graph " + std::to_string(rule.copy_graph) + " of " +
                  std::to_string(from.graphs()) + ", which does not have the scene's " + std::to_string(n) +
                  " objects");
    }
  }
  const Frame frame = push_frame(push);
  const int first = batch.total_nodes();
  const bool by_rule = rule.copy_from == nullptr && rule.radius > 0;
  RuleScratch local_scratch;
  RuleScratch& scratch = rule.scratch ? *rule.scratch : local_scratch;
  if (by_rule) scratch.local.resize(count);

  const std::size_t node_base = batch.nodes.size();
  batch.nodes.resize(node_base + static_cast<std::size_t>(n) * kNodeFeatures);
  // A batch whose earlier graphs have no shape rows (built by hand: every node a box) gets them now.
  for (std::size_t r = batch.shapes.size(); r < static_cast<std::size_t>(first) * kShapeFeatures; r += kShapeFeatures) {
    batch.shapes.push_back(1.0f);
    batch.shapes.push_back(0.0f);
  }
  batch.shapes.resize(static_cast<std::size_t>(first + n) * kShapeFeatures);
  batch.materials.resize(static_cast<std::size_t>(first + n) * kMaterialFeatures);
  for (int i = 0; i < n; ++i) {
    const Object local = to_frame(frame, world_scene.objects[i]);
    AxisMap map;
    if (!axes.empty()) {
      map = axes[i];
    } else if (frames == BoxFrames::canonical && local.shape == ShapeKind::box) {
      map = canonical_axes(local);  // a cylinder's input needs no relabelling
    }
    batch.node_axes.push_back(map);
    object_features(relabel_axes(local, map), &batch.nodes[node_base + i * kNodeFeatures]);
    shape_features(local, &batch.shapes[static_cast<std::size_t>(first + i) * kShapeFeatures]);
    material_features(local, &batch.materials[static_cast<std::size_t>(first + i) * kMaterialFeatures]);
    if (by_rule) scratch.local[i] = footprint(local);
  }
  const float* features = &batch.nodes[node_base];
  auto add_edge = [&](int r, int s) {
    for (int k = 0; k < kEdgeFeatures; ++k) {
      batch.edges.push_back(features[r * kNodeFeatures + k] - features[s * kNodeFeatures + k]);
    }
    batch.senders.push_back(first + s);
    batch.receivers.push_back(first + r);
  };
  const std::size_t edges_before = batch.senders.size();
  if (rule.copy_from) {
    const GraphBatch& from = *rule.copy_from;
    const int from_first = from.node_offset[rule.copy_graph];
    const std::int32_t e0 = from.edge_offset[rule.copy_graph], e1 = from.edge_offset[rule.copy_graph + 1];
    // `from` may be `batch` itself: reserve first, so that reading it by index stays valid.
    batch.senders.reserve(batch.senders.size() + (e1 - e0));
    batch.receivers.reserve(batch.receivers.size() + (e1 - e0));
    for (std::int32_t k = e0; k < e1; ++k) add_edge(from.receivers[k] - from_first, from.senders[k] - from_first);
  } else if (by_rule) {
    NearPairs local_near;
    const NearPairs* near = rule.near;
    if (!near) {
      local_near.build(world_scene, rule.radius);
      near = &local_near;
    }
    if (near->objects() != n) throw Error("graph: near pairs of another scene");
    mark_push_seeds(scratch.local, pusher, scratch.seed);
    scratch.seeds.clear();
    for (int i = 0; i < n; ++i) {
      if (scratch.seed[i]) scratch.seeds.push_back(i);
    }
    for_each_rule_edge(*near, scratch.seed, scratch.seeds, add_edge);
  } else {
    for (int r = 0; r < n; ++r) {
      for (int s = 0; s < n; ++s) {
        if (s != r) add_edge(r, s);
      }
    }
  }
  batch.pushers.push_back(static_cast<float>(pusher.width));
  batch.pushers.push_back(static_cast<float>(pusher.depth));
  batch.node_offset.push_back(first + n);
  batch.edge_offset.push_back(batch.total_edges() + static_cast<std::int32_t>(batch.senders.size() - edges_before));
}

void validate_pusher(const Pusher& pusher, const char* what) {
  for (const auto& [name, v] : {std::pair{"width", pusher.width}, std::pair{"depth", pusher.depth}}) {
    if (!(v >= 0.001 && v <= 1)) {  // NaN fails too
      char got[32];
      std::snprintf(got, sizeof got, "%g", v);
      throw Error(std::string(what) + " " + name + " must be in [0.001, 1] m, got " + got);
    }
  }
}

void append_push_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, BoxFrames frames,
                       const Pusher& pusher, double edge_radius) {
  if (!(edge_radius >= 0 && edge_radius <= kMaxEdgeRadiusMm / 1000.0)) {  // NaN fails too
    char got[32];
    std::snprintf(got, sizeof got, "%g", edge_radius);
    throw Error(std::string("graph: edge rule radius must be in [0, 10] m (0: complete), got ") + got);
  }
  append_graph(batch, world_scene, push, frames, {}, pusher, GraphEdges{.radius = edge_radius});
}

void append_push_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, const GraphBatch& before,
                       int graph, const Pusher& pusher) {
  if (graph < 0 || graph >= before.graphs())
    throw Error("graph: no graph " + std::to_string(graph) + " in a batch of " + std::to_string(before.graphs()));
  const std::size_t first = static_cast<std::size_t>(before.node_offset[graph]);
  const std::size_t n = static_cast<std::size_t>(before.node_offset[graph + 1]) - first;
  if (world_scene.objects.size() != n || before.node_axes.size() < first + n) {
    throw Error("graph: " + std::to_string(world_scene.objects.size()) + " objects after the push, " +
                std::to_string(n) + " in the graph before it");
  }
  append_graph(batch, world_scene, push, BoxFrames::given, std::span(before.node_axes).subspan(first, n), pusher,
               GraphEdges{.copy_from = &before, .copy_graph = graph});
}

int edge_radius_mm(double metres, const char* what) {
  const double mm = metres * 1000;
  if (!(metres >= 0 && mm <= kMaxEdgeRadiusMm) || std::abs(mm - std::round(mm)) > 1e-6) {  // NaN fails too
    char got[32];
    std::snprintf(got, sizeof got, "%g", metres);
    throw Error(std::string(what) + ": an edge rule radius is metres in [0, 10] in whole millimetres (0: complete " +
                "graphs), got " + got);
  }
  return static_cast<int>(std::lround(mm));
}

GraphBatch build_push_graphs(const Scene& world_scene, std::span<const Push> pushes, BoxFrames frames,
                             const Pusher& pusher, double edge_radius) {
  GraphBatch batch;
  for (const Push& p : pushes) append_push_graph(batch, world_scene, p, frames, pusher, edge_radius);
  return batch;
}

}  // namespace pushgn
