// Building complete directed graphs in the push frame (layout documented in pushgn/graph.hpp).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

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

namespace {

// The graph of `world_scene` in the push frame; object i relabelled by axes[i], or by its
// canonical axes when `axes` is empty.
void append_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, BoxFrames frames,
                  std::span<const AxisMap> axes, const Pusher& pusher) {
  validate_pusher(pusher, "graph: pusher");
  const std::size_t count = world_scene.objects.size();
  if (count == 0) throw Error("graph: scene has no objects");
  if (count > static_cast<std::size_t>(kMaxObjects)) {
    throw Error("graph: scene has " + std::to_string(count) + " objects, more than the " + std::to_string(kMaxObjects) +
                " a graph may have (its edges grow with the square)");
  }
  const int n = static_cast<int>(count);
  const Frame frame = push_frame(push);
  const int first = batch.total_nodes();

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
  }
  const float* features = &batch.nodes[node_base];
  for (int r = 0; r < n; ++r) {
    for (int s = 0; s < n; ++s) {
      if (s == r) continue;
      for (int k = 0; k < kEdgeFeatures; ++k) {
        batch.edges.push_back(features[r * kNodeFeatures + k] - features[s * kNodeFeatures + k]);
      }
      batch.senders.push_back(first + s);
      batch.receivers.push_back(first + r);
    }
  }
  batch.pushers.push_back(static_cast<float>(pusher.width));
  batch.pushers.push_back(static_cast<float>(pusher.depth));
  batch.node_offset.push_back(first + n);
  batch.edge_offset.push_back(batch.total_edges() + n * (n - 1));
}

}  // namespace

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
                       const Pusher& pusher) {
  append_graph(batch, world_scene, push, frames, {}, pusher);
}

void append_push_graph(GraphBatch& batch, const Scene& world_scene, const Push& push, std::span<const AxisMap> axes,
                       const Pusher& pusher) {
  if (axes.size() != world_scene.objects.size()) {
    throw Error("graph: " + std::to_string(axes.size()) + " axis relabellings for " +
                std::to_string(world_scene.objects.size()) + " objects");
  }
  append_graph(batch, world_scene, push, BoxFrames::given, axes, pusher);
}

GraphBatch build_push_graphs(const Scene& world_scene, std::span<const Push> pushes, BoxFrames frames,
                             const Pusher& pusher) {
  GraphBatch batch;
  for (const Push& p : pushes) append_push_graph(batch, world_scene, p, frames, pusher);
  return batch;
}

}  // namespace pushgn
