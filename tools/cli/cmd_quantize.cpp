// pushgn quantize: int8 calibration of a weight file from recorded pushes.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "args.hpp"
#include "commands.hpp"
#include "push_source.hpp"
#include "pushgn/pushgn.hpp"
#include "scene_pushers.hpp"

namespace pushgn::cli {

const char* const kQuantizeUsage =
    "usage: pushgn quantize --weights W.pgnw --data D --out W8.pgnw [--split train] [--pushes 2000]\n"
    "                       [--percentile 99.999]\n"
    "\n"
    "Calibrates the model for int8 inference (--int8, Precision::int8): runs N pushes of D, spread\n"
    "evenly over the split, through the plain fp32 forward pass and records, per process step, the\n"
    "given percentile of every hidden layer's outputs and of |x| of every latent block the core and\n"
    "decoder MLPs read, as their clips. W8 holds the same weights plus these clips (weight format\n"
    "version 4, docs/weight-format.md); with them the int8 path quantises every layer input with one\n"
    "static scale (hidden activations as bytes straight from the multiply's epilogue) instead of a\n"
    "scale per row found at run time: faster, a little less accurate (docs/performance.md,\n"
    "\"Calibrated int8\"). fp32 and bf16 predictions are unchanged.\n"
    "  --weights W      the model (.pgnw); an existing calibration is replaced\n"
    "  --data D         .pgnd dataset of the model's training distribution (its physics and scenes)\n"
    "  --split S        train (default), validation, test or all\n"
    "  --pushes N       calibration pushes (default 2000)\n"
    "  --percentile P   0 < P <= 100 (default 99.999; docs/performance.md, \"Calibrated int8\")\n"
    "  --out W8         the calibrated weight file\n";

int run_quantize(const std::vector<std::string>& argv) {
  const Args args(
      argv,
      {{"weights", true}, {"data", true}, {"out", true}, {"split", true}, {"pushes", true}, {"percentile", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const std::string weights = args.required("weights"), data = args.required("data"), out = args.required("out");
  const std::string split = args.get("split", "train");
  const long long wanted = args.integer("pushes", 2000);
  const double percentile = args.number("percentile", 99.999);
  if (wanted < 1 || wanted > 10'000'000) throw UsageError{"--pushes must be in [1, 10000000]"};
  if (!(percentile > 0 && percentile <= 100)) throw UsageError{"--percentile must be in (0, 100]"};
  std::optional<data::Split> which;
  try {
    which = eval::parse_split_option(split);
  } catch (const Error& e) {
    throw UsageError{std::string("--split: ") + e.what()};
  }

  const Model model = Model::load(weights);
  ModelParams params = model.params();  // an existing calibration is replaced (calibrate_int8)
  const Architecture& a = params.arch;
  eval::SpreadPushes source(data, which, wanted);
  std::optional<eval::ScenePushers> pushers;  // a model with pusher inputs reads each scene's own
  if (a.pusher_inputs) pushers.emplace(source.metadata_json(), data);
  std::vector<GraphBatch> batches(1);
  for (PushRecord r; source.next(r);) {
    if (batches.back().graphs() >= 256) batches.emplace_back();
    append_push_graph(batches.back(), r.before, r.push, a.box_frames, pushers ? pushers->of(r) : PusherSize{});
  }
  std::fprintf(stderr, "pushgn quantize: %lld pushes of %s (split %s), percentile %g\n", source.size(), data.c_str(),
               split.c_str(), percentile);
  ModelParams calibrated = calibrate_int8(params, batches, percentile);
  nlohmann::json meta = nlohmann::json::parse(params.metadata_json);
  meta["int8_calibration"] = {{"data", data},
                              {"split", split},
                              {"pushes", source.size()},
                              {"percentile", percentile},
                              {"source_weights", weights}};
  calibrated.metadata_json = meta.dump();
  write_weights(out, calibrated);
  std::printf("wrote %s: int8 clips of every hidden output and latent input from %lld pushes (percentile %g)\n",
              out.c_str(), source.size(), percentile);
  return 0;
}

}  // namespace pushgn::cli
