// Subcommands of the pushgn CLI. Each takes the arguments after its name and returns the
// process exit code; usage errors are thrown as UsageError, failures as pushgn::Error.
#pragma once

#include <string>
#include <vector>

namespace pushgn::cli {

struct Command {
  const char* name;
  const char* summary;
  const char* usage;  // full --help text
  int (*run)(const std::vector<std::string>& args);
  bool mpi = false;  // splits its work over MPI ranks (docs/cluster.md); others refuse to run under MPI
};

// Every registered subcommand, in the order `pushgn --help` lists them.
const std::vector<Command>& commands();

int run_predict(const std::vector<std::string>& args);
int run_estimate(const std::vector<std::string>& args);
int run_eval(const std::vector<std::string>& args);
int run_info(const std::vector<std::string>& args);
int run_random_weights(const std::vector<std::string>& args);
int run_plan(const std::vector<std::string>& args);
int run_render(const std::vector<std::string>& args);
int run_evalplan(const std::vector<std::string>& args);
int run_datagen(const std::vector<std::string>& args);
int run_merge(const std::vector<std::string>& args);
int run_convert(const std::vector<std::string>& args);
int run_datastats(const std::vector<std::string>& args);

extern const char* const kPredictUsage;
extern const char* const kEstimateUsage;
extern const char* const kEvalUsage;
extern const char* const kInfoUsage;
extern const char* const kRandomWeightsUsage;
extern const char* const kPlanUsage;
extern const char* const kRenderUsage;
extern const char* const kEvalplanUsage;
extern const char* const kDatagenUsage;
extern const char* const kMergeUsage;
extern const char* const kConvertUsage;
extern const char* const kDatastatsUsage;

}  // namespace pushgn::cli
