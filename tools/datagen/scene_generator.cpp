// Draw order per scene: physics (if randomised), boxes, then per push its plan.
#include "datagen/scene_generator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "datagen/push_simulator.hpp"
#include "datagen/random.hpp"
#include "datagen/sampling.hpp"
#include "dataset/motion.hpp"

namespace pushgn::datagen {

namespace {

// The salt of the per-object material stream: "MATERIAL" in ASCII.
constexpr std::uint64_t kMaterialSalt = 0x4D4154455249414CULL;

// One draw either way, so that the stream does not depend on the law.
double draw_law(const ObjectLaw& law, Rng& rng) {
  return law.log_uniform ? law.range.lo * std::exp(rng.uniform() * std::log(law.range.hi / law.range.lo))
                         : rng.uniform(law.range.lo, law.range.hi);
}

// Whether a generation records (and simulates) material per object: it draws material per object
// or holds cylinders, whose geoms carry their own friction triple.
bool per_object_material(const GeneratorConfig& c) {
  return c.scene.cylinders > 0 || c.randomization.object_friction || c.randomization.object_density;
}

// Each object's friction and density (docs/datagen.md): from a stream of its own, so that the
// scene's geometry and pushes never depend on the material options.
void draw_object_material(const GeneratorConfig& c, std::uint64_t scene, int attempt, std::size_t objects,
                          ScenePhysics& physics) {
  Rng rng(c.seed ^ kMaterialSalt, scene, static_cast<std::uint64_t>(attempt));
  physics.object_friction.assign(objects, physics.friction);
  physics.object_density.assign(objects, physics.density);
  for (std::size_t i = 0; i < objects; ++i) {
    if (c.randomization.object_friction) physics.object_friction[i] = draw_law(*c.randomization.object_friction, rng);
    if (c.randomization.object_density) physics.object_density[i] = draw_law(*c.randomization.object_density, rng);
  }
  physics.rolling = c.physics.rolling;
  physics.torsional = c.physics.torsional;
}

// What a version 2 record holds beyond the poses: every object's material, end velocity and rest.
void record_physics(const PushSimulator& sim, const ScenePhysics& physics, const std::vector<double>& friction,
                    const std::vector<double>& density, std::vector<ObjectMotion>& motion, data::Sample& s) {
  sim.read_motion(motion);
  s.physics.resize(motion.size());
  s.info.unsettled = false;
  for (std::size_t i = 0; i < motion.size(); ++i) {
    data::ObjectPhysics& p = s.physics[i];
    p.material_known = true;
    p.friction = friction[i];
    p.density = density[i];
    p.mass = sim.mass(i);
    p.velocity_known = true;
    p.linear_velocity = motion[i].linear;
    p.angular_velocity = motion[i].angular;
    p.unsettled = !motion[i].at_rest;
    s.info.unsettled = s.info.unsettled || p.unsettled;
  }
  s.record.pusher = Pusher{physics.pusher.width, physics.pusher.depth};
}

std::vector<data::Sample> simulate_scene(const GeneratorConfig& config, std::uint64_t scene, int attempt,
                                         const std::function<bool()>& stop) {
  Rng rng(config.seed, scene, static_cast<std::uint64_t>(attempt));
  ScenePhysics physics = draw_physics(config, rng);
  const std::vector<Object> objects = sample_objects(config.scene, rng);
  const bool version2 = dataset_format_version(config) >= 2;
  if (per_object_material(config)) draw_object_material(config, scene, attempt, objects.size(), physics);
  PushSimulator sim(objects, physics, config.settle, config.shortcuts);
  sim.settle();
  std::vector<ObjectMotion> motion;
  const bool own = !physics.object_friction.empty();
  const std::vector<double> friction =
      own ? physics.object_friction : std::vector<double>(objects.size(), physics.friction);
  const std::vector<double> density =
      own ? physics.object_density : std::vector<double>(objects.size(), physics.density);
  std::vector<data::Sample> samples(static_cast<std::size_t>(config.scene.pushes));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (stop && stop()) return {};
    data::Sample& s = samples[i];
    sim.read_objects(s.record.before.objects);
    const PlannedPush plan = plan_push(s.record.before.objects, physics.pusher, rng);
    const PushOutcome outcome = sim.push(plan.start, plan.push.endpoint, plan.target);
    sim.read_objects(s.record.after.objects);
    s.record.push = plan.push;
    s.record.scene_id = static_cast<long long>(scene);
    s.info = {scene,         static_cast<std::uint32_t>(i), plan.target,
              outcome.steps, outcome.target_touched,        data::any_tipped(s.record)};
    if (version2) record_physics(sim, physics, friction, density, motion, s);
    // A push recorded still moving: the next one starts from a scene at rest, or the scene is redrawn.
    if (!outcome.settled && config.settle.resettle_time > 0) {
      sim.settle(config.settle.resettle_time);
      if (!sim.at_rest())
        throw Error("still moving " + std::to_string(config.settle.resettle_time) + " s after push " +
                    std::to_string(i));
    }
  }
  return samples;
}

}  // namespace

SceneResult generate_scene(const GeneratorConfig& config, std::uint64_t scene, const std::function<bool()>& stop) {
  for (int attempt = 0;; ++attempt) {
    try {
      return {simulate_scene(config, scene, attempt, stop), attempt};
    } catch (const Error& e) {
      if (attempt + 1 == kSceneAttempts) {
        throw Error("scene " + std::to_string(scene) + ": " + e.what() + " (in all " + std::to_string(kSceneAttempts) +
                    " attempts)");
      }
    }
  }
}

}  // namespace pushgn::datagen
