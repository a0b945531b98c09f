// pushgn merge: join the shards of one generation into the single-run dataset.
#include <cstdio>

#include "args.hpp"
#include "commands.hpp"
#include "datagen/merge.hpp"

namespace pushgn::cli {

const char* const kMergeUsage =
    "usage: pushgn merge --out D PART1.pgnd PART2.pgnd ...\n"
    "\n"
    "Joins the K parts of a generation made with `pushgn datagen --shard k/K` (any order) into D,\n"
    "byte-identical to the same generation run without --shard. Fails, writing nothing, if a part\n"
    "is missing, repeated, incomplete or from other settings.\n";

int run_merge(const std::vector<std::string>& argv) {
  const Args args(argv, {{"out", true}});
  if (args.positional().empty()) throw UsageError{"expects the shard files to merge"};
  const datagen::MergeReport r = datagen::merge_shards(args.positional(), args.required("out"));
  std::printf("wrote %s: %llu shards, %llu scenes, %llu pushes\n", args.required("out").c_str(),
              static_cast<unsigned long long>(r.shards), static_cast<unsigned long long>(r.scenes),
              static_cast<unsigned long long>(r.pushes));
  return 0;
}

}  // namespace pushgn::cli
