// The generator's MuJoCo physics as a planner outcome model (the slow ground truth).
#pragma once

#include "datagen/config.hpp"
#include "datagen/scene_model.hpp"
#include "pushgn/planner.hpp"

namespace pushgn::cli {

// The generator's physics without domain randomisation (throws Error if `config` randomises).
datagen::ScenePhysics fixed_physics(const datagen::GeneratorConfig& config);

// Simulates every push from its scene (the scene taken to be at rest, settled once and every push
// started from that state), with the pusher starting as the planner's pusher does, and reads where
// the boxes settle.
class MujocoOutcomeModel final : public PushOutcomeModel {
 public:
  // Physics and settling as in the generator; `fixtures` are static boxes in every simulation.
  MujocoOutcomeModel(const datagen::ScenePhysics& physics, const datagen::SettleParams& settle,
                     const datagen::Shortcuts& shortcuts, std::vector<Object> fixtures = {});
  // Simulates each push on the same scene.
  void predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) override;
  // Simulates pushes[i] on scenes[i].
  void predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) override;
  // Simulates one push on one scene. A simulation MuJoCo gives up on (an unstable contact: a box
  // crushed between the pusher and a fixture, say) returns the scene unchanged, as a push that
  // moved nothing, and is counted in failed().
  Scene simulate(const Scene& scene, const Push& push) const;
  // Pushes simulated so far, and of them those MuJoCo gave up on.
  long long simulated() const { return simulated_; }
  long long failed() const { return failed_; }

 private:
  // Simulates each of `pushes` on `scene` into out[0..pushes.size()), from one settled simulation.
  void simulate_all(const Scene& scene, std::span<const Push> pushes, Scene* out) const;

  datagen::ScenePhysics physics_;
  datagen::SettleParams settle_;
  datagen::Shortcuts shortcuts_;
  Pusher pusher_;
  std::vector<Object> fixtures_;
  mutable long long simulated_ = 0, failed_ = 0;
};

// The object a push is aimed at: the one whose footprint holds the endpoint, else the nearest.
int push_target(const Scene& scene, const Push& push);

}  // namespace pushgn::cli
