// Ground-truth outcomes: one fresh MuJoCo scene per push, the generator's push procedure.
#include "mujoco_outcome.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "push_simulator.hpp"
#include "random.hpp"
#include "sampling.hpp"

namespace pushgn::cli {

datagen::ScenePhysics fixed_physics(const datagen::GeneratorConfig& config) {
  if (config.randomization.any()) throw Error("fixed_physics: the configuration randomises physics");
  datagen::Rng unused(0, 0);
  return datagen::draw_physics(config, unused);
}

Pusher planner_pusher(const datagen::PusherParams& p) {
  Pusher out;
  out.length = p.depth;
  out.width = p.width;
  out.height = p.height;
  out.clearance = p.clearance;
  out.approach = p.approach;
  return out;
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
      pusher_(planner_pusher(physics.pusher)),
      fixtures_(std::move(fixtures)) {}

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

void MujocoOutcomeModel::predict(const Scene& scene, std::span<const Push> pushes, std::vector<Scene>& out) {
  out.resize(pushes.size());
  for (std::size_t i = 0; i < pushes.size(); ++i) out[i] = simulate(scene, pushes[i]);
}

void MujocoOutcomeModel::predict(std::span<const Scene> scenes, std::span<const Push> pushes, std::vector<Scene>& out) {
  if (scenes.size() != pushes.size()) throw Error("simulate: scenes and pushes differ in number");
  out.resize(pushes.size());
  for (std::size_t i = 0; i < pushes.size(); ++i) out[i] = simulate(scenes[i], pushes[i]);
}

}  // namespace pushgn::cli
