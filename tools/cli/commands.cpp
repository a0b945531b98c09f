// The table of subcommands.
#include "commands.hpp"

namespace pushgn::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"predict", "predict the scene after a push", kPredictUsage, run_predict},
      {"eval", "measure prediction accuracy on recorded pushes (Table III)", kEvalUsage, run_eval},
      {"info", "show a weight file's architecture and metadata", kInfoUsage, run_info},
      {"random-weights", "write an untrained model with random weights", kRandomWeightsUsage, run_random_weights},
  };
  return table;
}

}  // namespace pushgn::cli
