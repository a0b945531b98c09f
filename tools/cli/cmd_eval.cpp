// pushgn eval: prediction accuracy on recorded pushes, the analogue of the paper's Table III.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "mpi_world.hpp"
#include "precision_option.hpp"
#include "pusher_option.hpp"
#include "pushgn/pushgn.hpp"
#include "trainer/evaluate.hpp"

namespace pushgn::cli {
namespace {

// The ranks of an MPI job as evaluate()'s processes (docs/cluster.md, "Evaluation").
class MpiEvalWorkers final : public eval::EvalWorkers {
 public:
  explicit MpiEvalWorkers(const MpiWorld& world) : world_(world) {}
  int rank() const override { return world_.rank; }
  int size() const override { return world_.size; }
  void send_poses(std::span<const double> poses) override { mpi_send(0, poses); }
  void receive_poses(int from, std::span<double> poses) override { mpi_receive(from, poses); }

 private:
  MpiWorld world_;
};

}  // namespace

const char* const kEvalUsage =
    "usage: pushgn eval --weights W.pgnw --data D [--split all|train|validation|test] [--json]\n"
    "                   [--boxes all|off-base|base] [--pusher W,D] [--hide-material] [--mirror-average]\n"
    "                   [--bf16 | --int8] [--threads T] [--allow-unfinished] [--allow-untrained-object-counts]\n"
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
    "  --pusher W,D  the pusher's width across the push and depth along it, metres, for records\n"
    "                without their own \"pusher\" (read by models with pusher inputs; a dataset whose\n"
    "                generator settings give another is an error; docs/json-formats.md)\n"
    "  --hide-material  tell the model no object's friction or mass, though the data records them\n"
    "                (a model with material inputs then reads its prior: the robot that is not told;\n"
    "                default: each object's material as recorded; docs/material-estimation.md)\n"
    "  --mirror-average  predict each push and its mirror image and average the two (twice the\n"
    "                cost; PredictorOptions::mirror_average)\n"
    "  --bf16, --int8  predict with the process block in bf16, or most of the model in int8, as\n"
    "                plan and evalplan can (default fp32; docs/performance.md)\n"
    "  --threads T   predictor threads (default 0: all cores; under MPI give each rank its share)\n"
    "  --json        print one JSON object instead of the table\n"
    "  --allow-unfinished  read a dataset still being generated up to its last complete record\n"
    "  --allow-untrained-object-counts  also predict pushes whose scene's object count lies outside the\n"
    "                counts the model was trained on (pushgn info; default: an error; docs/model.md)\n"
    "Under MPI (mpirun -np N pushgn eval ...) the ranks share the predictions and rank 0 prints\n"
    "the one-process output, byte for byte (docs/cluster.md).\n";

int run_eval(const std::vector<std::string>& argv) {
  const Args args(argv, {{"weights", true},
                         {"data", true},
                         {"split", true},
                         {"boxes", true},
                         {"pusher", true},
                         {"hide-material", false},
                         {"json", false},
                         {"mirror-average", false},
                         {"bf16", false},
                         {"int8", false},
                         {"allow-unfinished", false},
                         {"allow-untrained-object-counts", false},
                         {"threads", true}});
  if (!args.positional().empty()) throw UsageError{"unexpected argument '" + args.positional()[0] + "'"};
  const std::string weights = args.required("weights");
  eval::EvalRequest request;
  request.data = args.required("data");
  request.split = args.get("split", "all");
  request.boxes = args.get("boxes", "all");
  request.allow_unfinished = args.has("allow-unfinished");
  request.hide_material = args.has("hide-material");
  if (args.has("pusher")) request.pusher = parse_pusher_option(args.get("pusher", ""));
  try {
    eval::check_request(request);
  } catch (const Error& e) {
    throw UsageError{std::string("--") + e.what()};
  }
  PredictorOptions options;
  options.mirror_average = args.has("mirror-average");
  options.precision = parse_precision_flags(args);
  options.allow_untrained_object_counts = args.has("allow-untrained-object-counts");
  const long long threads = args.integer("threads", 0);
  if (threads < 0 || threads > 1024) throw UsageError{"--threads expects 0 (all cores) to 1024"};
  options.threads = static_cast<int>(threads);
  Predictor predictor(Model::load(weights), options);
  const MpiWorld world = mpi_world();
  MpiEvalWorkers workers(world);
  const eval::EvalResult result = eval::evaluate(predictor, request, &workers);
  if (world.rank != 0) return 0;  // rank 0 holds the table

  if (args.has("json")) {
    nlohmann::json j = eval::result_json(result, request);
    j["weights"] = weights;
    std::printf("%s\n", j.dump().c_str());
  } else {
    const std::string precision =
        options.precision == Precision::fp32 ? "" : std::string(" (") + precision_name(options.precision) + ")";
    char pusher[64] = "";
    if (request.pusher) {
      std::snprintf(pusher, sizeof pusher, ", --pusher %g x %g m", request.pusher->width, request.pusher->depth);
    }
    std::printf("weights: %s%s%s\ndata: %s (split %s%s%s%s%s)\n%s", weights.c_str(),
                options.mirror_average ? " (mirror-averaged)" : "", precision.c_str(), request.data.c_str(),
                request.split.c_str(), request.boxes == "all" ? "" : (", boxes " + request.boxes).c_str(), pusher,
                request.hide_material ? ", material hidden" : "", result.data_finished ? "" : ", unfinished file",
                result.table.to_text().c_str());
  }
  return 0;
}

}  // namespace pushgn::cli
