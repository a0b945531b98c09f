// Ground-truth outcomes: one fresh MuJoCo scene per push, the generator's push procedure.
#include "mujoco_outcome.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "datagen/push_simulator.hpp"
#include "datagen/random.hpp"
#include "datagen/sampling.hpp"

namespace pushgn::cli {

datagen::ScenePhysics fixed_physics(const datagen::GeneratorConfig& config) {
  if (config.randomization.any()) throw Error("fixed_physics: the configuration randomises physics");
  datagen::Rng unused(0, 0);
  return datagen::draw_physics(config, unused);
}

int push_target(const Scene& scene, const Push& push) {
  int nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (footprint_contains(footprint(o), {push.endpoint[0], push.endpoint[1]})) return static_cast<int>(i);
    const double d = std::hypot(o.position[0] - push.endpoint[0], o.position[1] - push.endpoint[1]);
    if (d < best) best = d, nearest = static_cast<int>(i);
  }
  return nearest;
}

MujocoOutcomeModel::MujocoOutcomeModel(const datagen::ScenePhysics& physics, const datagen::SettleParams& settle,
                                       const datagen::Shortcuts& shortcuts, std::vector<Object> fixtures)
    : physics_(physics),
      settle_(settle),
      shortcuts_(shortcuts),
      pusher_(physics.pusher),
      fixtures_(std::move(fixtures)) {}

namespace {

// Equal poses and sizes, object by object (names aside).
bool same_scene(const Scene& a, const Scene& b) {
  if (a.objects.size() != b.objects.size()) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Object &x = a.objects[i], &y = b.objects[i];
    if (x.position != y.position || x.rotation != y.rotation || x.size != y.size) return false;
  }
  return true;
}

}  // namespace

Scene MujocoOutcomeModel::simulate(const Scene& scene, const Push& push) const {
  const int target = push_target(scene, push);
  ++simulated_;
  Scene out;
  try {
    datagen::PushSimulator sim(scene.objects, physics_, settle_, shortcuts_, fixtures_);
    sim.settle();  // read poses lose the contacts' slight penetration; let them find it again
    sim.push(push_start(scene.objects[target], push, pusher_), push.endpoint, static_cast<std::uint32_t>(target));
    sim.read_objects(out.objects);
  } catch (const Error&) {
    ++failed_;
    return scene;
  }
  for (std::size_t i = 0; i < out.objects.size(); ++i) out.objects[i].name = scene.objects[i].name;
  return out;
}

void MujocoOutcomeModel::simulate_all(const Scene& scene, std::span<const Push> pushes, Scene* out) const {
  // One build and settle for all the pushes, each started from the saved settled state: the same
  // numbers as a fresh simulation per push (test MujocoOutcome.OneSettledSceneForManyPushes).
  std::optional<datagen::PushSimulator> sim;
  datagen::PushSimulator::State settled;
  try {
    sim.emplace(scene.objects, physics_, settle_, shortcuts_, fixtures_);
    sim->settle();
    settled = sim->save();
  } catch (const Error&) {
    sim.reset();  // every push of this scene would fail alike
  }
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    ++simulated_;
    Scene& o = out[i];
    try {
      if (!sim) throw Error("scene failed to settle");
      sim->restore(settled);
      const int target = push_target(scene, pushes[i]);
      sim->push(push_start(scene.objects[target], pushes[i], pusher_), pushes[i].endpoint,
                static_cast<std::uint32_t>(target));
      sim->read_objects(o.objects);
      for (std::size_t k = 0; k < o.objects.size(); ++k) o.objects[k].name = scene.objects[k].name;
    } catch (const Error&) {
      ++failed_;
      o = scene;
    }
  }
}

void MujocoOutcomeModel::predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) {
  out.resize(pushes.size());
  simulate_all(scene, pushes, out.data());
}

void MujocoOutcomeModel::predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) {
  if (scenes.size() != pushes.size()) throw Error("simulate: scenes and pushes differ in number");
  out.resize(pushes.size());
  // Runs of one scene (a planner node's candidates come together) share a simulation.
  for (std::size_t i = 0; i < scenes.size();) {
    std::size_t j = i + 1;
    while (j < scenes.size() && same_scene(scenes[j], scenes[i])) ++j;
    simulate_all(scenes[i], pushes.subspan(i, j - i), out.data() + i);
    i = j;
  }
}

}  // namespace pushgn::cli
