// pushgn estimate: each object's friction and mass from the pushes a robot observed in one scene
// (docs/material-estimation.md).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "pusher_option.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kEstimateUsage =
    "usage: pushgn estimate --weights W.pgnw --observed PUSHES.jsonl [--pusher W,D] [--json]\n"
    "                       [--hypotheses 64] [--iterations 5] [--elites 16] [--seed 1]\n"
    "\n"
    "Estimates each object's sliding friction and mass from pushes observed in one scene: every\n"
    "record of PUSHES.jsonl is one executed push (objects_before, push, objects_after, as observed;\n"
    "the same objects in every record). The model needs material inputs (pushgn info). Objects that\n"
    "never moved keep the prior. Method and defaults: docs/material-estimation.md.\n"
    "  --weights W     model weight file (.pgnw) with material inputs\n"
    "  --observed F    JSON Lines push records (docs/json-formats.md)\n"
    "  --pusher W,D    the pusher of records without their own \"pusher\" (default 0.08,0.03)\n"
    "  --json          print {\"objects\": [{name, touched, friction, ln_friction_sd, mass, ln_mass_sd}]}\n"
    "  --hypotheses N, --iterations N, --elites N, --seed S   the search's settings\n";

int run_estimate(const std::vector<std::string>& argv) {
  const Args args(argv, {{"weights", true},
                         {"observed", true},
                         {"pusher", true},
                         {"json", false},
                         {"hypotheses", true},
                         {"iterations", true},
                         {"elites", true},
                         {"seed", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  MaterialEstimatorOptions o;
  const auto bounded = [&](const char* name, int fallback, int lo, int hi) {
    const long long v = args.integer(name, fallback);
    if (v < lo || v > hi)
      throw UsageError{"--" + std::string(name) + " must be in " + std::to_string(lo) + ".." + std::to_string(hi)};
    return static_cast<int>(v);
  };
  o.hypotheses = bounded("hypotheses", o.hypotheses, 2, 4096);
  o.iterations = bounded("iterations", o.iterations, 1, 100);
  o.elites = bounded("elites", o.elites, 1, o.hypotheses);
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 1));
  const Pusher fallback = args.has("pusher") ? parse_pusher_option(args.get("pusher", "")) : Pusher{};
  const std::string path = args.required("observed");
  std::vector<ObservedPush> observed;
  PushRecordReader reader(path);
  for (PushRecord r; reader.next(r);) observed.push_back({r.before, r.push, r.after, r.pusher.value_or(fallback)});
  if (observed.empty()) throw Error(path + ": no push records");
  Predictor predictor(Model::load(args.required("weights")));
  const std::vector<MaterialBelief> beliefs = MaterialEstimator(predictor, o).estimate(observed);

  const Scene& scene = observed[0].before;
  if (args.has("json")) {
    nlohmann::json objects = nlohmann::json::array();
    for (std::size_t i = 0; i < beliefs.size(); ++i) {
      const MaterialBelief& b = beliefs[i];
      objects.push_back({{"name", scene.objects[i].name},
                         {"touched", b.touched},
                         {"friction", b.friction},
                         {"ln_friction_sd", b.ln_friction_sd},
                         {"mass", b.mass},
                         {"ln_mass_sd", b.ln_mass_sd}});
    }
    std::printf("%s\n", nlohmann::json{{"observed_pushes", observed.size()}, {"objects", objects}}.dump(2).c_str());
    return 0;
  }
  std::printf("%zu observed pushes; median and 68 %% range (x/ exp(sd)):\n", observed.size());
  std::printf("  %-16s %-9s %-24s %s\n", "object", "", "friction", "mass (kg)");
  for (std::size_t i = 0; i < beliefs.size(); ++i) {
    const MaterialBelief& b = beliefs[i];
    const std::string name = object_label(scene, i);
    std::printf("  %-16s %-9s %.3f (%.3f-%.3f)      %.3f (%.3f-%.3f)\n", name.c_str(), b.touched ? "moved" : "prior",
                b.friction, b.friction / std::exp(b.ln_friction_sd), b.friction * std::exp(b.ln_friction_sd), b.mass,
                b.mass / std::exp(b.ln_mass_sd), b.mass * std::exp(b.ln_mass_sd));
  }
  return 0;
}

}  // namespace pushgn::cli
