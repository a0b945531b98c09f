// Joining the shards of one generation into the dataset a single run would have written.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pushgn::datagen {

struct MergeReport {
  std::uint64_t shards = 0;
  std::uint64_t scenes = 0;
  std::uint64_t pushes = 0;
};

// Merges the K shards (any order) of one generation into `out`, byte-identical to the unsharded
// run. Throws Error, writing nothing, if the inputs differ in settings, a shard is missing or
// repeated, or a shard does not hold exactly its scenes.
MergeReport merge_shards(const std::vector<std::string>& inputs, const std::string& out);

}  // namespace pushgn::datagen
