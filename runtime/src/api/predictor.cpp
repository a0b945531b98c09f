// Predictor: graph building, the forward pass (the batched executor, or the reference forward
// when asked), and decoding back to world-frame scenes.
#include <cstdio>
#include <optional>
#include <string>

#include "exec/batch_plan.hpp"
#include "exec/executor.hpp"
#include "exec/predictor_options.hpp"
#include "graph/interaction_edges.hpp"
#include "model/reference_forward.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"
#include "pushgn/model.hpp"

namespace pushgn {

std::size_t batch_bytes(std::size_t nodes, std::size_t edges) {
  // Per node: features in, prediction out, the relabelling, the offsets' share (<= 1 graph per
  // node), the pusher's share (<= 1 graph per node), the shape and material rows; per edge: features
  // in and out, sender, receiver.
  const std::size_t per_node =
      (2 * kNodeFeatures + kPusherFeatures + kShapeFeatures + kMaterialFeatures) * sizeof(float) + sizeof(AxisMap) +
      2 * sizeof(std::int32_t);
  const std::size_t per_edge = 2 * kEdgeFeatures * sizeof(float) + 2 * sizeof(std::int32_t);
  return nodes * per_node + edges * per_edge;
}

struct Predictor::Workspace {
  PredictorOptions options;
  std::optional<detail::Executor> executor;  // empty when options.reference
  GraphBatch batch;
  GraphPrediction prediction;
  Scene mirrored, mirrored_out;  // mirror_average: one push's mirrored scene, then its outcome
  NearPairs near;                // a model with an edge rule: the pairs of the scene last built for
  RuleScratch rule_scratch;
};

Predictor::Predictor(Model model) : Predictor(std::move(model), PredictorOptions{}) {}

Predictor::Predictor(Model model, const PredictorOptions& options)
    : model_(std::move(model)), ws_(std::make_unique<Workspace>()) {
  ws_->options = options;
  const detail::ExecutorConfig config = detail::resolve_options(ws_->options);
  if (!ws_->options.reference) ws_->executor.emplace(model_, config);
}

Predictor::~Predictor() = default;
Predictor::Predictor(Predictor&&) noexcept = default;
Predictor& Predictor::operator=(Predictor&&) noexcept = default;

const PredictorOptions& Predictor::options() const { return ws_->options; }

namespace {

// Node rows always; edge rows only when `edges` (scene prediction ignores them).
void forward(std::optional<detail::Executor>& executor, const ModelParams& params, const GraphBatch& batch,
             GraphPrediction& out, bool edges) {
  if (executor) {
    executor->run(batch, out, edges);  // validates the batch
  } else {
    detail::validate_graph_batch(batch, node_input_schema(params.arch));
    detail::reference_forward(params, batch, out);
  }
}

// Decodes graph g of the prediction into a world-frame scene, each object in the caller's own
// description (names, shapes, sizes and material from the input; a box's rotation un-relabelled, a
// cylinder's turned to its predicted axis). Assigns field by field so that a reused `out` keeps its
// strings' memory.
void decode(const GraphPrediction& pred, const GraphBatch& batch, int g, const Scene& input, const Push& push,
            Scene& out) {
  const Frame frame = push_frame(push);
  out.objects.resize(input.objects.size());
  for (std::size_t i = 0; i < input.objects.size(); ++i) {
    const std::size_t node = static_cast<std::size_t>(batch.node_offset[g]) + i;
    const float* f = &pred.nodes[node * kNodeFeatures];
    const Object& in = input.objects[i];
    Object& r = out.objects[i];
    r.name = in.name;
    r.size = in.size;
    r.shape = in.shape;
    r.friction = in.friction;
    r.mass = in.mass;
    switch (in.shape) {
      case ShapeKind::box: {
        const Object o = from_frame(frame, object_from_features(f));
        r.position = o.position;
        r.rotation = unrelabel_rotation(o.rotation, batch.node_axes[node]);
        break;
      }
      case ShapeKind::cylinder: {
        const Object local_in = to_frame(frame, in);
        const Vec3 near{local_in.rotation[2], local_in.rotation[5], local_in.rotation[8]};
        Object local = local_in;
        local.position = {f[0], f[1], f[2]};
        const Vec3 a = cylinder_axis_from_features(f, near);
        local.rotation = turned_to_axis(local_in.rotation, a);
        const Object o = from_frame(frame, local);
        r.position = o.position;
        r.rotation = o.rotation;
        break;
      }
    }
  }
}

// Whether a scene of `objects` objects lies outside a known trained range that the options do not waive.
bool refused_count(const Model& model, const PredictorOptions& options, std::size_t objects) {
  const ObjectCounts& trained = model.trained_objects();
  return trained.known() && !trained.contains(objects) && !options.allow_untrained_object_counts;
}

// Refuses a call with a scene of more than options.max_objects objects, or one outside the
// model's trained object counts (unless allowed), or whose graphs would take more than
// options.max_batch_bytes or more edges than the batch's 32-bit offsets hold, before anything is
// built. `scene_of(i)` is push i's scene; each push makes `copies` graphs (2 with mirror averaging).
template <class SceneOf>
void check_batch_size(const Predictor& predictor, std::size_t pushes, std::size_t copies, SceneOf scene_of) {
  const PredictorOptions& options = predictor.options();
  std::size_t nodes = 0, edges = 0;
  for (std::size_t i = 0; i < pushes; ++i) {
    const std::size_t n = scene_of(i).objects.size();
    if (n > static_cast<std::size_t>(options.max_objects)) {
      char each[32];
      const double one = double(batch_bytes(n, 0)) + double(n) * double(n - 1) * double(batch_bytes(0, 1));
      std::snprintf(each, sizeof each, "%.3g MiB", one / double(1u << 20));
      throw Error("predict: scene " + std::to_string(i) + " has " + std::to_string(n) +
                  " objects, more than the limit of " + std::to_string(options.max_objects) +
                  " (PredictorOptions::max_objects; at most " + std::to_string(kMaxObjects) +
                  "); its complete graph has " + std::to_string(n) + " x " + std::to_string(n - 1) + " edges, " + each +
                  " per push");
    }
    if (refused_count(predictor.model(), options, n))  // the message only when it is needed: no allocation
      predictor.check_trained_objects(n, "predict: scene " + std::to_string(i));
    nodes += copies * n;
    edges += copies * n * (n - 1);  // n <= max_objects <= 256, copies <= 2: the sums stay far below 2^64
  }
  const std::size_t bytes = batch_bytes(nodes, edges);
  constexpr std::size_t kMaxRows = 0x7FFFFFFF;  // GraphBatch offsets are int32
  if (bytes > options.max_batch_bytes || nodes > kMaxRows || edges > kMaxRows) {
    char need[32], limit[32];
    std::snprintf(need, sizeof need, "%.2f GiB", double(bytes) / double(1u << 30));
    std::snprintf(limit, sizeof limit, "%.2f GiB", double(options.max_batch_bytes) / double(1u << 30));
    std::string why;
    if (bytes > options.max_batch_bytes)
      why += std::string(", over the limit of ") + limit + " (PredictorOptions::max_batch_bytes)";
    if (nodes > kMaxRows || edges > kMaxRows) why += ", more rows than a batch can index (2^31 - 1)";
    if (copies > 1) why += " (each push twice: mirror_average)";
    throw Error("predict: " + std::to_string(pushes) + " pushes over " + std::to_string(nodes) +
                " objects in all make " + std::to_string(edges) + " edges, " + need + " of graphs" + why +
                "; split the pushes into smaller calls");
  }
}

void check_scene(const Scene& scene, const Architecture& arch) {
  if (scene.objects.empty()) throw Error("predict: scene has no objects");
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (!is_valid_object(o)) validate_object(o, "predict: object " + std::to_string(i));
    if (o.shape != ShapeKind::box && !arch.shape_inputs) {
      throw Error("predict: object " + std::to_string(i) + (o.name.empty() ? "" : " (\"" + o.name + "\")") + " is a " +
                  shape_name(o.shape) +
                  ", and the model reads boxes only (it has no shape inputs; docs/model.md, \"Shape inputs\")");
    }
  }
}

// The mean orientation of one box predicted twice, a and b: the nearest rotation to (a + b') / 2
// where b' = b S is b turned by the half-turn symmetry S of a cuboid (identity or 180 degrees
// about one of its own axes) that brings it closest to a. A box is the same box under these turns,
// so two predictions half a turn apart (a box on the push line turned +90 or -90 degrees) are one
// pose, not opposite ones whose matrix mean would be degenerate.
Mat3 mean_box_rotation(const Mat3& a, const Mat3& b) {
  // b S negates two of b's columns; trace(a^T b S) = sum_j s_j (a_j . b_j) over the columns j.
  double dot[3];
  for (int j = 0; j < 3; ++j) dot[j] = a[j] * b[j] + a[3 + j] * b[3 + j] + a[6 + j] * b[6 + j];
  static constexpr int kSigns[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  int best = 0;
  double best_trace = dot[0] + dot[1] + dot[2];
  for (int s = 1; s < 4; ++s) {
    const double t = kSigns[s][0] * dot[0] + kSigns[s][1] * dot[1] + kSigns[s][2] * dot[2];
    if (t > best_trace) best = s, best_trace = t;
  }
  Mat3 mean;
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j) mean[3 * r + j] = 0.5 * (a[3 * r + j] + kSigns[best][j] * b[3 * r + j]);
  return nearest_rotation(mean);
}

// `scene` mirrored across the push line (mirrored_across_push), into `out` (its memory reused).
void mirror_scene(const Frame& push_frame, const Scene& scene, Scene& out) {
  out.objects.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object m = mirrored_across_push(push_frame, scene.objects[i]);
    Object& r = out.objects[i];
    r.name = scene.objects[i].name;
    r.position = m.position;
    r.rotation = m.rotation;
    r.size = m.size;
    r.shape = m.shape;
    r.friction = m.friction;
    r.mass = m.mass;
  }
}

// The mean axis of one cylinder predicted twice: the axis lines of a and b averaged (b's signed to
// a's), and a turned to it.
Mat3 mean_cylinder_rotation(const Mat3& a, const Mat3& b) {
  const double dot = a[2] * b[2] + a[5] * b[5] + a[8] * b[8];
  const double s = dot < 0 ? -1.0 : 1.0;
  const Vec3 mean{0.5 * (a[2] + s * b[2]), 0.5 * (a[5] + s * b[5]), 0.5 * (a[8] + s * b[8])};
  return turned_to_axis(a, mean);
}

}  // namespace

void Predictor::check_trained_objects(std::size_t objects, const std::string& what) const {
  if (!refused_count(model_, ws_->options, objects)) return;
  const ObjectCounts& trained = model_.trained_objects();
  throw Error(what + " has " + std::to_string(objects) +
              " objects, outside the object counts the model was trained on (" + std::to_string(trained.min) + "-" +
              std::to_string(trained.max) +
              "), where its predictions are unchecked (docs/model.md, \"Trained object counts\"); to predict anyway "
              "set PredictorOptions::allow_untrained_object_counts (C: "
              "pushgn_predictor_options.allow_untrained_object_counts; CLI: --allow-untrained-object-counts; "
              "Python: allow_untrained_object_counts=True)");
}

void Predictor::predict_graphs(const GraphBatch& batch, GraphPrediction& out) {
  if (model_.trained_objects().known() && !ws_->options.allow_untrained_object_counts) {
    // Offsets are validated by the forward pass; only well-formed ones are read here.
    for (std::size_t g = 0; g + 1 < batch.node_offset.size(); ++g) {
      const std::int64_t n = std::int64_t{batch.node_offset[g + 1]} - batch.node_offset[g];
      if (n >= 0 && refused_count(model_, ws_->options, static_cast<std::size_t>(n)))
        check_trained_objects(static_cast<std::size_t>(n), "predict_graphs: graph " + std::to_string(g));
    }
  }
  forward(ws_->executor, model_.params(), batch, out, true);
}

void Predictor::predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) {
  check_scene(scene, model_.architecture());
  run_scenes(
      pushes.size(), [&](std::size_t) -> const Scene& { return scene; }, pushes, {}, out);
}

void Predictor::predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) {
  predict(scenes, pushes, {}, out);
}

void Predictor::set_pusher(const Pusher& pusher) {
  validate_pusher(pusher, "predictor: pusher");
  ws_->options.pusher = pusher;
}

void Predictor::predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::span<const Pusher> pushers,
                        std::vector<Scene>& out) {
  if (scenes.size() != pushes.size())
    throw Error("predict: " + std::to_string(scenes.size()) + " scenes but " + std::to_string(pushes.size()) +
                " pushes");
  // Empty `pushers`: the public overload without them (options().pusher for every push).
  if (!pushers.empty() && pushers.size() != pushes.size())
    throw Error("predict: " + std::to_string(pushers.size()) + " pushers for " + std::to_string(pushes.size()) +
                " pushes");
  for (const Scene& s : scenes) check_scene(s, model_.architecture());
  run_scenes(
      scenes.size(), [&](std::size_t i) -> const Scene& { return scenes[i]; }, pushes, pushers, out);
}

template <class SceneOf>
void Predictor::run_scenes(std::size_t count, SceneOf scene_of, std::span<const Push> pushes,
                           std::span<const Pusher> pushers, std::vector<Scene>& out) {
  Workspace& w = *ws_;
  const bool mirror = w.options.mirror_average;
  const std::size_t copies = mirror ? 2 : 1;  // graph copies * i + c: the push, then its mirror image
  check_batch_size(*this, count, copies, scene_of);
  w.batch.clear();
  const Architecture& arch = model_.architecture();
  GraphEdges edges{.radius = arch.edge_radius_mm / 1000.0, .near = &w.near, .scratch = &w.rule_scratch};
  const Scene* near_of = nullptr;  // the scene w.near holds the pairs of, within this call
  for (std::size_t i = 0; i < count; ++i) {
    const Pusher& pusher = pushers.empty() ? w.options.pusher : pushers[i];
    const Scene& scene = scene_of(i);
    if (edges.radius > 0 && near_of != &scene) {  // footprint gaps serve every push of one scene
      w.near.build(scene, edges.radius);
      near_of = &scene;
    }
    append_graph(w.batch, scene, pushes[i], arch.box_frames, {}, pusher, edges);
    if (mirror) {
      // The mirror image has the same edges (the rule is symmetric about the push line); copied,
      // so that a borderline gap cannot differ between the two.
      mirror_scene(push_frame(pushes[i]), scene, w.mirrored);
      append_graph(w.batch, w.mirrored, pushes[i], arch.box_frames, {}, pusher,
                   GraphEdges{.copy_from = &w.batch, .copy_graph = w.batch.graphs() - 1});
    }
  }
  out.resize(count);
  if (count == 0) return;
  forward(w.executor, model_.params(), w.batch, w.prediction, false);
  for (std::size_t i = 0; i < count; ++i) {
    const Scene& scene = scene_of(i);
    decode(w.prediction, w.batch, static_cast<int>(copies * i), scene, pushes[i], out[i]);
    if (!mirror) continue;
    // The mirrored graph decodes against the mirrored scene (a cylinder turns from its input pose).
    mirror_scene(push_frame(pushes[i]), scene, w.mirrored);
    decode(w.prediction, w.batch, static_cast<int>(copies * i + 1), w.mirrored, pushes[i], w.mirrored_out);
    const Frame frame = push_frame(pushes[i]);
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
      const Object back = mirrored_across_push(frame, w.mirrored_out.objects[k]);
      Object& o = out[i].objects[k];
      for (int j = 0; j < 3; ++j) o.position[j] = 0.5 * (o.position[j] + back.position[j]);
      o.rotation = o.shape == ShapeKind::cylinder ? mean_cylinder_rotation(o.rotation, back.rotation)
                                                  : mean_box_rotation(o.rotation, back.rotation);
    }
  }
}

}  // namespace pushgn
