// The table of subcommands.
#include "commands.hpp"

namespace pushgn::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"predict", "predict the scene after a push", kPredictUsage, run_predict},
      {"plan", "plan pushes that make a goal of spatial relations true", kPlanUsage, run_plan},
      {"render", "draw a recorded push (before, true after, predicted) as SVG", kRenderUsage, run_render},
      {"evalplan", "evaluate the planner closed-loop in MuJoCo", kEvalplanUsage, run_evalplan, true},
      {"eval", "measure prediction accuracy on recorded pushes (Table III)", kEvalUsage, run_eval, true},
      {"estimate", "estimate objects' friction and mass from observed pushes", kEstimateUsage, run_estimate},
      {"info", "show a weight file's architecture and metadata", kInfoUsage, run_info},
      {"random-weights", "write an untrained model with random weights", kRandomWeightsUsage, run_random_weights},
      {"datagen", "simulate pushes in MuJoCo into a dataset (.pgnd)", kDatagenUsage, run_datagen, true},
      {"merge", "join the shards of a generation into one dataset", kMergeUsage, run_merge},
      {"convert", "convert a dataset to or from JSON Lines push records", kConvertUsage, run_convert},
      {"datastats", "dataset statistics (the paper's Table II)", kDatastatsUsage, run_datastats},
  };
  return table;
}

}  // namespace pushgn::cli
