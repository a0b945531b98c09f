// pushgn datastats: the paper's Table II for a dataset.
#include <cstdio>
#include <optional>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "datagen/config.hpp"
#include "dataset/dataset.hpp"
#include "dataset/stats.hpp"
#include "physics_text.hpp"

namespace pushgn::cli {

const char* const kDatastatsUsage =
    "usage: pushgn datastats D.pgnd [--split train|validation|test] [--json]\n"
    "\n"
    "Streams a dataset and prints the analogue of the paper's Table II: mean and standard deviation\n"
    "of every object's position change (cm) and orientation change (degrees) per push, overall and\n"
    "per object count, the share of pushes that moved nothing (no object moved 1 mm or turned\n"
    "1 degree), the share with tipping (an object's up axis tilted over 5 degrees) and the mean\n"
    "simulation steps per push.\n"
    "  --split S   only the scenes of split S (70/20/10 by scene)\n"
    "  --json      print the figures as JSON\n";

int run_datastats(const std::vector<std::string>& argv) {
  const Args args(argv, {{"split", true}, {"json", false}});
  if (args.positional().size() != 1) throw UsageError{"expects exactly one dataset"};
  std::optional<data::Split> split;
  if (args.has("split")) {
    try {
      split = data::parse_split(args.get("split", ""));
    } catch (const Error& e) {
      throw UsageError{std::string("--split: ") + e.what()};
    }
  }
  const data::DatasetStats stats = data::dataset_stats(args.positional()[0], split ? &*split : nullptr);
  if (args.has("json")) {
    std::printf("%s\n", data::stats_to_json(stats).c_str());
    return 0;
  }
  std::printf("%s: %llu scenes, %llu pushes%s\n", args.positional()[0].c_str(),
              static_cast<unsigned long long>(stats.scenes), static_cast<unsigned long long>(stats.all.pushes),
              split ? (std::string(", split ") + data::split_name(*split)).c_str() : "");
  const data::Reader reader(args.positional()[0]);
  std::printf("physics: %s\n\n", physics_text(datagen::config_from_metadata(reader.metadata_json())).c_str());
  std::fputs(data::stats_to_table(stats).c_str(), stdout);
  return 0;
}

}  // namespace pushgn::cli
