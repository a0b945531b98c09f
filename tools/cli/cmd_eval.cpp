// pushgn eval: prediction accuracy on recorded pushes, the analogue of the paper's Table III.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "accuracy.hpp"
#include "args.hpp"
#include "commands.hpp"
#include "motion.hpp"
#include "push_source.hpp"
#include "pushgn/pushgn.hpp"

namespace pushgn::cli {

const char* const kEvalUsage =
    "usage: pushgn eval --weights W.pgnw --data D [--split all|train|validation|test] [--json]\n"
    "                   [--boxes all|off-base|base] [--allow-unfinished]\n"
    "\n"
    "Predicts every recorded push of D with the runtime and compares with what really happened\n"
    "(docs/accuracy.md): mean and std of the position error (cm, box centres) and orientation error\n"
    "(deg, geodesic angle after projecting the prediction to a rotation) over all objects, over\n"
    "objects that moved more than 1 cm, per object count, beside the \"no change\" baseline, and\n"
    "relative to the mean true change.\n"
    "  --weights W   model weight file (.pgnw)\n"
    "  --data D      .pgnd dataset or .jsonl push records (JSON Lines need \"scene\" keys for --split)\n"
    "  --split S     only pushes of scenes in split S (70/20/10 by scene); default all\n"
    "  --boxes B     off-base: only pushes whose scene before has a box lying on another face (its\n"
    "                z axis over 5 degrees from up); base: only the others; default all\n"
    "  --json        print one JSON object instead of the table\n"
    "  --allow-unfinished  read a dataset still being generated up to its last complete record\n";

namespace {

constexpr std::size_t kChunk = 512;  // pushes predicted per call

}  // namespace

int run_eval(const std::vector<std::string>& argv) {
  const Args args(argv, {{"weights", true},
                         {"data", true},
                         {"split", true},
                         {"boxes", true},
                         {"json", false},
                         {"allow-unfinished", false}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const std::string weights = args.required("weights"), data = args.required("data"), split = args.get("split", "all");
  std::optional<data::Split> which;
  try {
    which = eval::parse_split_option(split);
  } catch (const Error&) {
    throw UsageError{"--split expects all, train, validation or test, got '" + split + "'"};
  }
  const std::string boxes = args.get("boxes", "all");
  if (boxes != "all" && boxes != "off-base" && boxes != "base") {
    throw UsageError{"--boxes expects all, off-base or base, got '" + boxes + "'"};
  }
  Predictor predictor(Model::load(weights));
  eval::PushSource source(
      data, which, args.has("allow-unfinished") ? data::OpenMode::allow_unfinished : data::OpenMode::finished_only);
  eval::AccuracyTable table;

  std::vector<PushRecord> records;
  std::vector<Scene> scenes, predicted;
  std::vector<Push> pushes;
  auto flush = [&] {
    scenes.clear();
    pushes.clear();
    for (const PushRecord& r : records) {
      scenes.push_back(r.before);
      pushes.push_back(r.push);
    }
    predictor.predict(scenes, pushes, predicted);
    for (std::size_t i = 0; i < records.size(); ++i) table.add(records[i].before, records[i].after, predicted[i]);
    records.clear();
  };
  for (PushRecord r; source.next(r);) {
    if (boxes != "all" && data::any_off_base(r.before) != (boxes == "off-base")) continue;
    records.push_back(std::move(r));
    if (records.size() == kChunk) flush();
  }
  if (!records.empty()) flush();
  if (table.pushes() == 0) {
    throw Error(data + ": no pushes" + (which ? " in split " + split : std::string()) +
                (boxes != "all" ? " with --boxes " + boxes : std::string()));
  }

  if (args.has("json")) {
    nlohmann::json j = table.to_json();
    j["weights"] = weights;
    j["data"] = data;
    j["split"] = split;
    j["boxes"] = boxes;
    j["data_finished"] = source.finished();
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("weights: %s\ndata: %s (split %s%s%s)\n%s", weights.c_str(), data.c_str(), split.c_str(),
                boxes == "all" ? "" : (", boxes " + boxes).c_str(), source.finished() ? "" : ", unfinished file",
                table.to_text().c_str());
  }
  return 0;
}

}  // namespace pushgn::cli
