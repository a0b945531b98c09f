// Outcome models: what the planner asks of a predictor, and the learned model as one.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "pushgn/model.hpp"
#include "pushgn/pusher.hpp"
#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// Predicts scenes after pushes; the planner calls it with whole batches of candidates.
class PushOutcomeModel {
 public:
  virtual ~PushOutcomeModel() = default;
  // out[i]: `scene` after pushes[i].
  virtual void predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) = 0;
  // out[i]: scenes[i] after pushes[i] (equal lengths).
  virtual void predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) = 0;
  // The most objects per scene it predicts; the planner refuses larger scenes before any work.
  virtual std::size_t max_objects() const { return static_cast<std::size_t>(-1); }
  // Throws Error, `what` beginning its message, when it refuses scenes of `objects` objects for
  // another reason than max_objects() (the learned model: outside its trained object counts); the
  // planner asks before any work. Default: it refuses none.
  virtual void check_object_count(std::size_t /*objects*/, const std::string& /*what*/) const {}
  // The pusher of the planner's setup, given before any prediction and whenever the setup
  // changes; a model that depends on the pusher's size uses it (default: ignored). May throw Error.
  virtual void set_pusher(const Pusher& /*pusher*/) {}
};

// The learned model as an outcome model (owns its Predictor workspace).
class PredictorOutcomeModel final : public PushOutcomeModel {
 public:
  // Binds a model.
  explicit PredictorOutcomeModel(Model model);
  // Binds a model and chooses how the Predictor runs it (threads, instruction set, precision).
  PredictorOutcomeModel(Model model, const PredictorOptions& options);
  // Predicts one scene under many pushes in one network batch.
  void predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) override;
  // Predicts many (scene, push) pairs in one network batch.
  void predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) override;
  // The predictor's PredictorOptions::max_objects.
  std::size_t max_objects() const override;
  // The predictor's check of the model's trained object counts (Predictor::check_trained_objects).
  void check_object_count(std::size_t objects, const std::string& what) const override;
  // Predicts for this pusher (width, and length as the depth along the push) when the model has
  // pusher inputs (Predictor::set_pusher); other models ignore it.
  void set_pusher(const Pusher& pusher) override;

 private:
  Predictor predictor_;
};

}  // namespace pushgn
#pragma GCC visibility pop
