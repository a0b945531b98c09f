// Predictor: graph building, the forward pass, and decoding back to world-frame scenes.
#include "model/reference_forward.hpp"
#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"
#include "pushgn/model.hpp"

namespace pushgn {

struct Predictor::Workspace {
  GraphBatch batch;
  GraphPrediction prediction;
};

Predictor::Predictor(Model model) : model_(std::move(model)), ws_(std::make_unique<Workspace>()) {}
Predictor::~Predictor() = default;
Predictor::Predictor(Predictor&&) noexcept = default;
Predictor& Predictor::operator=(Predictor&&) noexcept = default;

void Predictor::predict_graphs(const GraphBatch& batch, GraphPrediction& out) {
  detail::reference_forward(model_.params(), batch, out);
}

namespace {

// Decodes graph g of the prediction into a world-frame scene; names and sizes come from the input.
void decode(const GraphPrediction& pred, const GraphBatch& batch, int g, const Scene& input, const Push& push, Scene& out) {
  const Frame frame = push_frame(push);
  out.objects.resize(input.objects.size());
  for (std::size_t i = 0; i < input.objects.size(); ++i) {
    const float* f = &pred.nodes[(batch.node_offset[g] + i) * kNodeFeatures];
    Object o = from_frame(frame, object_from_features(f));
    o.name = input.objects[i].name;
    o.size = input.objects[i].size;
    out.objects[i] = std::move(o);
  }
}

void check_scene(const Scene& scene) {
  if (scene.objects.empty()) throw Error("predict: scene has no objects");
  for (std::size_t i = 0; i < scene.objects.size(); ++i) validate_object(scene.objects[i], "predict: object " + std::to_string(i));
}

}  // namespace

void Predictor::predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) {
  check_scene(scene);
  ws_->batch.clear();
  for (const Push& p : pushes) append_push_graph(ws_->batch, scene, p);
  out.resize(pushes.size());
  if (pushes.empty()) return;
  predict_graphs(ws_->batch, ws_->prediction);
  for (std::size_t i = 0; i < pushes.size(); ++i) decode(ws_->prediction, ws_->batch, static_cast<int>(i), scene, pushes[i], out[i]);
}

void Predictor::predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) {
  if (scenes.size() != pushes.size()) throw Error("predict: " + std::to_string(scenes.size()) + " scenes but " + std::to_string(pushes.size()) + " pushes");
  ws_->batch.clear();
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    check_scene(scenes[i]);
    append_push_graph(ws_->batch, scenes[i], pushes[i]);
  }
  out.resize(pushes.size());
  if (pushes.empty()) return;
  predict_graphs(ws_->batch, ws_->prediction);
  for (std::size_t i = 0; i < pushes.size(); ++i) decode(ws_->prediction, ws_->batch, static_cast<int>(i), scenes[i], pushes[i], out[i]);
}

}  // namespace pushgn
