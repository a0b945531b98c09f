// pushgn render: a recorded push drawn top-down (before, true after, predicted) to inspect errors.
#include <fstream>

#include "args.hpp"
#include "commands.hpp"
#include "planner/plan_picture.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kRenderUsage =
    "usage: pushgn render --record R.jsonl [--line N] [--weights W.pgnw] --svg OUT.svg\n"
    "\n"
    "Draws one push record top-down: the scene before (solid), the true scene after (outline)\n"
    "and, with --weights, the model's prediction (translucent), with the error per object.\n"
    "  --record R   JSON Lines push records (docs/json-formats.md)\n"
    "  --line N     the record's line number (default: the first record)\n"
    "  --weights W  model to compare with\n"
    "  --svg OUT    the picture to write\n";

int run_render(const std::vector<std::string>& argv) {
  const Args args(argv, {{"record", true}, {"line", true}, {"weights", true}, {"svg", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const std::string svg_path = args.required("svg");
  const long long wanted = args.integer("line", 0);
  if (wanted < 0) throw UsageError{"--line must be >= 1"};
  const std::string path = args.required("record");
  PushRecordReader reader(path);
  PushRecord record;
  bool found = false;
  while (reader.next(record)) {
    if (wanted == 0 || reader.line() == wanted) {
      found = true;
      break;
    }
  }
  if (!found) throw Error(path + ": no push record" + (wanted ? " on line " + std::to_string(wanted) : ""));
  std::optional<Scene> predicted;
  if (args.has("weights")) {
    Predictor predictor(Model::load(args.get("weights", "")));
    std::vector<Scene> out;
    predictor.predict(record.before, std::span(&record.push, 1), out);
    predicted = out[0];
  }
  std::ofstream out(svg_path, std::ios::binary);
  out << record_svg(record, predicted, Pusher{});
  if (!out) throw Error(svg_path + ": cannot write");
  return 0;
}

}  // namespace pushgn::cli
