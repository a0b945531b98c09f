// pushgn convert: .pgnd dataset <-> JSON Lines push records.
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "dataset/convert.hpp"
#include "dataset/dataset.hpp"
#include "trainer/scene_pushers.hpp"

namespace pushgn::cli {

const char* const kConvertUsage =
    "usage: pushgn convert IN OUT [--metadata M.json]\n"
    "\n"
    "Converts a .pgnd dataset to JSON Lines push records (docs/json-formats.md, each line with an\n"
    "extra \"info\" object) or JSON Lines back to a dataset; the direction follows IN's content.\n"
    "  --metadata M   dataset -> JSON Lines: also write the dataset's metadata JSON to M;\n"
    "                 JSON Lines -> dataset: use M as the metadata, so a round trip gives the\n"
    "                 original bytes\n"
    "Dataset -> JSON Lines: each record gets its \"pusher\" where the dataset's generator settings\n"
    "give it. JSON Lines -> dataset: records without \"info\" get their target (nearest object to\n"
    "e) and flags derived from the poses and 0 steps; object names and pushers are not stored in\n"
    "datasets.\n";

int run_convert(const std::vector<std::string>& argv) {
  const Args args(argv, {{"metadata", true}});
  if (args.positional().size() != 2) throw UsageError{"expects an input and an output file"};
  const std::string& in = args.positional()[0];
  const std::string& out = args.positional()[1];
  const std::string metadata = args.get("metadata", "");
  if (data::looks_like_dataset(in)) {
    eval::ScenePushers pushers(data::Reader(in).metadata_json(), in);
    const data::ConvertReport r =
        data::dataset_to_jsonl(in, out, metadata, [&](const PushRecord& record) { return pushers.find(record); });
    std::printf("wrote %s: %llu push records\n", out.c_str(), static_cast<unsigned long long>(r.pushes));
    return 0;
  }
  const data::ConvertReport r = data::jsonl_to_dataset(in, out, metadata);
  std::printf("wrote %s: %llu pushes\n", out.c_str(), static_cast<unsigned long long>(r.pushes));
  if (r.info_derived) {
    std::fprintf(stderr, "note: %llu records had no \"info\": target and flags derived from the poses, steps 0\n",
                 static_cast<unsigned long long>(r.info_derived));
  }
  if (r.names_dropped) {
    std::fprintf(stderr, "note: object names of %llu records were dropped (datasets do not store names)\n",
                 static_cast<unsigned long long>(r.names_dropped));
  }
  if (r.pushers_dropped) {
    std::fprintf(stderr,
                 "note: the \"pusher\" of %llu records was dropped (a dataset holds its pusher only in the "
                 "generator settings of its metadata)\n",
                 static_cast<unsigned long long>(r.pushers_dropped));
  }
  return 0;
}

}  // namespace pushgn::cli
