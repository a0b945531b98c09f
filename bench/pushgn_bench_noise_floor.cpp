// pushgn-bench-noise-floor: the accuracy no model of the paper's input can beat on our physics.
//
// The model sees a push in the push frame only. Turning the whole scene and the push about the
// vertical through the push endpoint leaves that input unchanged, yet MuJoCo's outcome changes:
// its default pyramidal friction cones are anisotropic in world directions (docs/datagen.md). For
// two outcomes A, B of the same input and any prediction m,
// |A - B| <= |A - m| + |m - B|, so every model's mean error is at least half the mean distance
// between two such outcomes (positions; the geodesic angle for orientations, also a metric).
// --vary material | pusher | physics asks the same of what a model does not see in randomised
// data: the same scene and push re-simulated with the scene's friction and density, or the
// pusher's width and depth, or all four redrawn from the data's randomisation ranges.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "cone_option.hpp"
#include "datagen/config.hpp"
#include "datagen/random.hpp"
#include "datagen/scene_generator.hpp"
#include "dataset/motion.hpp"
#include "planner/mujoco_outcome.hpp"
#include "pushgn/geometry.hpp"
#include "trainer/push_source.hpp"

namespace {

using namespace pushgn;

int usage(int code) {
  std::fputs(
      "usage: pushgn-bench-noise-floor --data D [--split S] [--pushes N] [--yaws K] [--seed X]\n"
      "                                [--cone C] [--vary V] [--json]\n"
      "Re-simulates N pushes of D (default 300, spread evenly over split S, default test) in MuJoCo\n"
      "with the physics D's metadata records (friction, density, pusher, cones; per-scene draws of\n"
      "randomised physics re-derived from seed and scene): once as recorded and K times (default 3) with scene\n"
      "and push turned about the vertical through the push endpoint by a random yaw. In the push\n"
      "frame all K + 1 have the same model input, so half their mean pairwise distance is a lower\n"
      "bound on any model's mean error (position and orientation), printed beside the data's mean\n"
      "change: the relative-error floor. Also: how well the yaw-0 re-simulation reproduces the\n"
      "recorded outcome, and the error of predicting each outcome by the mean of the others.\n"
      "--cone pyramidal|elliptic simulates with those friction cones instead of D's.\n"
      "--vary yaw (default) turns the scene as above; --vary material | pusher | physics instead\n"
      "re-simulates the unturned scene K times with the scene's friction and density, or the\n"
      "pusher's width and depth, or all four, redrawn from D's randomisation ranges (a model\n"
      "that is not told them cannot tell those outcomes apart: the floor of not seeing them).\n",
      code == 0 ? stdout : stderr);
  return code;
}

// What the K extra simulations of a push change: its yaw, or physics the model is not told.
enum class Vary { yaw, material, pusher, physics };

Vary parse_vary(const std::string& v) {
  if (v == "yaw") return Vary::yaw;
  if (v == "material") return Vary::material;
  if (v == "pusher") return Vary::pusher;
  if (v == "physics") return Vary::physics;
  throw cli::UsageError{"--vary must be yaw, material, pusher or physics, not '" + v + "'"};
}

// `base` with the varied quantities redrawn from their randomisation ranges.
datagen::ScenePhysics redraw(datagen::ScenePhysics base, const datagen::Randomization& r, Vary vary,
                             datagen::Rng& rng) {
  const auto draw = [&rng](const std::optional<datagen::Range>& range, double& value) {
    if (range) value = rng.uniform(range->lo, range->hi);
  };
  if (vary == Vary::material || vary == Vary::physics) {
    draw(r.friction, base.friction);
    draw(r.density, base.density);
  }
  if (vary == Vary::pusher || vary == Vary::physics) {
    draw(r.pusher_width, base.pusher.width);
    draw(r.pusher_depth, base.pusher.depth);
  }
  return base;
}

// The scene and push turned by `yaw` about the vertical through the push endpoint.
std::pair<Scene, Push> turned(const Scene& scene, const Push& push, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Push p = push;
  p.direction = {c * push.direction[0] - s * push.direction[1], s * push.direction[0] + c * push.direction[1], 0};
  const Frame from = push_frame(push), to = push_frame(p);
  Scene out = scene;
  for (Object& o : out.objects) o = from_frame(to, to_frame(from, o));
  return {out, p};
}

struct Sums {
  double n = 0, position = 0, orientation = 0;  // metres, radians
  void add(double dp, double da, double weight = 1) {
    n += weight, position += weight * dp, orientation += weight * da;
  }
  void add(const Sums& o) { n += o.n, position += o.position, orientation += o.orientation; }
  nlohmann::json json(double change_cm, double change_deg) const {
    const double cm = n ? 100 * position / n : 0, deg = n ? orientation / n * 180 / M_PI : 0;
    return {{"position_cm", cm},
            {"orientation_deg", deg},
            {"relative_position", change_cm > 0 ? cm / change_cm : 0},
            {"relative_orientation", change_deg > 0 ? deg / change_deg : 0}};
  }
};

struct Group {
  Sums change, floor, leave_one_out, reproduction;
  void add(const Group& o) {
    change.add(o.change), floor.add(o.floor), leave_one_out.add(o.leave_one_out), reproduction.add(o.reproduction);
  }
  nlohmann::json json() const {
    const double cm = change.n ? 100 * change.position / change.n : 0;
    const double deg = change.n ? change.orientation / change.n * 180 / M_PI : 0;
    return {{"objects", change.n},
            {"mean_change", {{"position_cm", cm}, {"orientation_deg", deg}}},
            {"lower_bound", floor.json(cm, deg)},
            {"leave_one_out_mean", leave_one_out.json(cm, deg)},
            {"yaw0_vs_recorded", reproduction.json(cm, deg)}};
  }
};

// Mean of positions and the nearest rotation to the mean rotation matrix of `objects`.
Object mean_object(const std::vector<const Object*>& objects) {
  Object m = *objects[0];
  m.position = {};
  Mat3 r{};
  for (const Object* o : objects) {
    for (int i = 0; i < 3; ++i) m.position[i] += o->position[i] / static_cast<double>(objects.size());
    for (int i = 0; i < 9; ++i) r[i] += o->rotation[i];
  }
  m.rotation = nearest_rotation(r);
  return m;
}

double distance(const Object& a, const Object& b) { return data::position_change(a, b); }
double angle(const Object& a, const Object& b) { return data::orientation_change(a, b); }

}  // namespace

int main(int argc, char** argv) {
  std::string data, split_name;
  long long pushes = 0, yaws = 0, seed = 0;
  bool json = false;
  std::optional<bool> elliptic;
  Vary vary = Vary::yaw;
  std::string vary_name;
  try {
    const cli::Args a(std::vector<std::string>(argv + 1, argv + argc), {{"data", true},
                                                                        {"split", true},
                                                                        {"pushes", true},
                                                                        {"yaws", true},
                                                                        {"seed", true},
                                                                        {"cone", true},
                                                                        {"vary", true},
                                                                        {"json", false}});
    data = a.required("data");
    split_name = a.get("split", "test");
    pushes = a.integer("pushes", 300);
    yaws = a.integer("yaws", 3);
    seed = a.integer("seed", 1);
    if (a.has("cone")) elliptic = cli::parse_cone_option(a.get("cone", ""));
    json = a.has("json");
    vary_name = a.get("vary", "yaw");
    vary = parse_vary(vary_name);
    if (pushes < 1 || yaws < 1) throw cli::UsageError{"--pushes and --yaws must be at least 1"};
  } catch (const cli::HelpRequested&) {
    return usage(0);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "pushgn-bench-noise-floor: %s\n", e.message.c_str());
    return usage(2);
  }

  try {
    // N pushes spread evenly over the split.
    eval::SpreadPushes source(data, eval::parse_split_option(split_name), pushes);
    pushes = source.size();

    // The data's own physics (JSON Lines carry no metadata: the generator's defaults).
    datagen::GeneratorConfig config = datagen::config_from_metadata(source.metadata_json());
    if (elliptic) config.physics.elliptic_cones = *elliptic;
    const char* cone = config.physics.elliptic_cones ? "elliptic" : "pyramidal";
    const datagen::Randomization& ranges = config.randomization;
    if ((vary == Vary::material && !ranges.friction && !ranges.density) ||
        (vary == Vary::pusher && !ranges.pusher_width && !ranges.pusher_depth) ||
        (vary == Vary::physics && !ranges.any())) {
      throw Error(data + ": its metadata randomises none of what --vary " + vary_name +
                  " redraws (\"randomization\" in docs/dataset-format.md)");
    }

    // "all", "moved_over_1cm" (objects whose recorded centre travelled more than 1 cm) and one
    // group per object count of the scene.
    std::map<std::string, Group> groups;
    long long done = 0;
    const bool counter = !json && isatty(STDERR_FILENO);  // a bar on a terminal, not lines in a log
    for (PushRecord record; source.next(record);) {
      ++done;
      if (counter) std::fprintf(stderr, "\r%lld/%lld pushes", done, pushes);
      // Outcomes in the push frame of their own push: the model's view of each. The yaws of a
      // push depend only on (seed, push index): the same on every platform.
      datagen::Rng rng(static_cast<std::uint64_t>(seed), static_cast<std::uint64_t>(source.index()));
      // The scene's own physics, re-derived when randomised per scene (the yaw-0 row checks it).
      const datagen::ScenePhysics physics =
          datagen::scene_physics(config, static_cast<std::uint64_t>(std::max(0LL, record.scene_id)));
      std::vector<std::vector<Object>> outcomes;
      for (long long k = 0; k <= yaws; ++k) {
        const bool turn = vary == Vary::yaw;
        const auto [scene, push] = turned(record.before, record.push, k == 0 || !turn ? 0.0 : rng.uniform(-M_PI, M_PI));
        const cli::MujocoOutcomeModel mujoco(k == 0 || turn ? physics : redraw(physics, ranges, vary, rng),
                                             config.settle, config.shortcuts);
        const Scene after = mujoco.simulate(scene, push);
        const Frame f = push_frame(push);
        std::vector<Object> local;
        for (const Object& o : after.objects) local.push_back(to_frame(f, o));
        outcomes.push_back(std::move(local));
      }
      const Frame f = push_frame(record.push);
      for (std::size_t j = 0; j < record.before.objects.size(); ++j) {
        const Object& before = record.before.objects[j];
        const Object recorded = to_frame(f, record.after.objects[j]);
        const double change = distance(before, record.after.objects[j]);
        // This object's figures, computed once and added to each of its groups.
        Group one;
        one.change.add(change, angle(before, record.after.objects[j]));
        one.reproduction.add(distance(outcomes[0][j], recorded), angle(outcomes[0][j], recorded));
        const double pairs = static_cast<double>(yaws * (yaws + 1) / 2);
        for (long long a = 0; a <= yaws; ++a) {
          std::vector<const Object*> others;
          for (long long b = 0; b <= yaws; ++b) {
            if (b != a) others.push_back(&outcomes[b][j]);
            if (b > a)
              one.floor.add(distance(outcomes[a][j], outcomes[b][j]) / 2, angle(outcomes[a][j], outcomes[b][j]) / 2,
                            1 / pairs);
          }
          const Object m = mean_object(others);
          one.leave_one_out.add(distance(outcomes[a][j], m), angle(outcomes[a][j], m),
                                1 / static_cast<double>(yaws + 1));
        }
        std::vector<Group*> of_object = {&groups["all"],
                                         &groups[std::to_string(record.before.objects.size()) + " objects"]};
        if (change > 0.01) of_object.push_back(&groups["moved_over_1cm"]);
        for (Group* g : of_object) g->add(one);
      }
    }
    if (counter) std::fprintf(stderr, "\n");
    nlohmann::json out = {
        {"data", data}, {"split", split_name}, {"pushes", done},    {"yaws", yaws},
        {"seed", seed}, {"cones", cone},       {"vary", vary_name}, {"groups", nlohmann::json::object()}};
    nlohmann::json& rows = out["groups"];
    for (const auto& [name, g] : groups) rows[name] = g.json();
    if (json) {
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    std::printf("%lld pushes of %s (%s split), %lld %s each, %s cones\n", done, data.c_str(), split_name.c_str(), yaws,
                vary == Vary::yaw ? "random yaws" : ("redraws of the " + vary_name).c_str(), cone);
    std::printf("%-18s %8s | %22s | %22s | %22s | %22s\n", "objects", "count", "mean change", "floor (lower bound)",
                "leave-one-out mean", "yaw 0 vs recorded");
    std::vector<std::string> order = {"all", "moved_over_1cm"};
    for (const auto& [name, g] : groups) {
      if (name != "all" && name != "moved_over_1cm") order.push_back(name);
    }
    for (const std::string& key : order) {
      if (!rows.contains(key)) continue;
      const nlohmann::json& g = rows[key];
      auto cell = [&](const char* k) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%6.3f cm %6.3f deg", g[k]["position_cm"].get<double>(),
                      g[k]["orientation_deg"].get<double>());
        return std::string(buf);
      };
      auto rel = [&](const char* k) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%5.1f %% %5.1f %%", 100 * g[k]["relative_position"].get<double>(),
                      100 * g[k]["relative_orientation"].get<double>());
        return std::string(buf);
      };
      std::printf("%-18s %8.0f | %22s | %22s | %22s | %22s\n", key.c_str(), g["objects"].get<double>(),
                  cell("mean_change").c_str(), cell("lower_bound").c_str(), cell("leave_one_out_mean").c_str(),
                  cell("yaw0_vs_recorded").c_str());
      std::printf("%-18s %8s | %22s | %22s | %22s | %22s\n", "  of mean change", "", "", rel("lower_bound").c_str(),
                  rel("leave_one_out_mean").c_str(), rel("yaw0_vs_recorded").c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgn-bench-noise-floor: %s\n", e.what());
    return 1;
  }
}
