// The learned model behind the planner's outcome-model interface.
#include "pushgn/outcome_model.hpp"

namespace pushgn {

PredictorOutcomeModel::PredictorOutcomeModel(Model model) : predictor_(std::move(model)) {}

PredictorOutcomeModel::PredictorOutcomeModel(Model model, const PredictorOptions& options)
    : predictor_(std::move(model), options) {}

void PredictorOutcomeModel::predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) {
  predictor_.predict(scene, pushes, out);
}

void PredictorOutcomeModel::predict(std::span<const Scene> scenes, std::span<const Push> pushes,
                                    std::vector<Scene>& out) {
  predictor_.predict(scenes, pushes, out);
}

std::size_t PredictorOutcomeModel::max_objects() const {
  return static_cast<std::size_t>(predictor_.options().max_objects);
}

void PredictorOutcomeModel::check_object_count(std::size_t objects, const std::string& what) const {
  predictor_.check_trained_objects(objects, what);
}

void PredictorOutcomeModel::set_pusher(const Pusher& pusher) {
  // Only a model that reads the pusher can object to its size.
  if (predictor_.model().architecture().pusher_inputs) predictor_.set_pusher(pusher);
}

}  // namespace pushgn
