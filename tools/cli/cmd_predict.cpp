// pushgn predict: one push on a scene file, printed as a table or a JSON push record.
#include <cmath>
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "push_spec.hpp"
#include "pusher_option.hpp"
#include "pushgn/graph.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kPredictUsage =
    "usage: pushgn predict --weights W.pgnw --scene S.json --push \"dx,dy,dz;ex,ey,ez\" [--json]\n"
    "                      [--max-objects 64] [--allow-untrained-object-counts] [--pusher W,D] [--mirror-average]\n"
    "\n"
    "Predicts where every object of the scene ends up after one push.\n"
    "  --weights W   model weight file (.pgnw)\n"
    "  --scene S     scene file {\"objects\":[{\"name\",\"position\",\"rotation\",\"size\"},...]}\n"
    "  --push P      push direction d (horizontal) and endpoint e, world frame, metres:\n"
    "                \"dx,dy,dz;ex,ey,ez\"; e is where the pusher's centre stops\n"
    "  --json        print a JSON push record (objects_before, push, objects_after)\n"
    "  --max-objects N  largest scene accepted, 1..256 (default 64; the work grows as N^2)\n"
    "  --allow-untrained-object-counts  predict a scene whose object count lies outside the counts\n"
    "                the model was trained on (pushgn info; default: an error; docs/model.md)\n"
    "  --pusher W,D  the pusher's width across the push and depth along it, metres (default\n"
    "                0.08,0.03); read by models with pusher inputs, ignored by others\n"
    "  --mirror-average  also predict the push's mirror image and average the two (more accurate,\n"
    "                twice the cost; docs/accuracy.md)\n";

int run_predict(const std::vector<std::string>& argv) {
  const Args args(argv, {{"weights", true},
                         {"scene", true},
                         {"push", true},
                         {"json", false},
                         {"max-objects", true},
                         {"allow-untrained-object-counts", false},
                         {"pusher", true},
                         {"mirror-average", false}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  PredictorOptions options;
  const long long max_objects = args.integer("max-objects", options.max_objects);
  if (max_objects < 1 || max_objects > kMaxObjects) {
    throw UsageError{"--max-objects must be in 1.." + std::to_string(kMaxObjects)};
  }
  options.max_objects = static_cast<int>(max_objects);
  options.mirror_average = args.has("mirror-average");
  options.allow_untrained_object_counts = args.has("allow-untrained-object-counts");
  if (args.has("pusher")) options.pusher = parse_pusher_option(args.get("pusher", ""));
  const Push push = validated_push(parse_push_spec(args.required("push")), "--push");
  const Scene scene = load_scene(args.required("scene"));
  Predictor predictor(Model::load(args.required("weights")), options);

  std::vector<Scene> after;
  predictor.predict(scene, std::span(&push, 1), after);

  if (args.has("json")) {
    PushRecord record{scene, push, after[0], -1, std::nullopt};
    std::printf("%s\n", push_record_to_json(record).c_str());
    return 0;
  }
  std::printf("push: direction (%.3f, %.3f, %.3f), endpoint (%.3f, %.3f, %.3f) m\n\n", push.direction[0],
              push.direction[1], push.direction[2], push.endpoint[0], push.endpoint[1], push.endpoint[2]);
  std::printf("%-16s %-26s %-26s %10s %12s\n", "object", "before x y z (m)", "after x y z (m)", "moved (cm)",
              "turned (deg)");
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& b = scene.objects[i];
    const Object& a = after[0].objects[i];
    const double moved =
        std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1], a.position[2] - b.position[2]);
    const std::string name = object_label(scene, i);
    std::printf("%-16s %8.3f %8.3f %8.3f  %8.3f %8.3f %8.3f  %10.2f %12.2f\n", name.c_str(), b.position[0],
                b.position[1], b.position[2], a.position[0], a.position[1], a.position[2], 100.0 * moved,
                orientation_change(b, a) * 180.0 / M_PI);
  }
  return 0;
}

}  // namespace pushgn::cli
