// Conversion between .pgnd datasets and JSON Lines push records (docs/json-formats.md).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "pushgn/types.hpp"

namespace pushgn::data {

struct ConvertReport {
  std::uint64_t pushes = 0;
  std::uint64_t names_dropped = 0;    // JSON records whose object names the binary format cannot hold
  std::uint64_t info_derived = 0;     // JSON records without "info": target and flags derived from the poses
  std::uint64_t pushers_dropped = 0;  // JSON records with a "pusher", which the binary format cannot hold
};

// The pusher of a dataset's push record where the dataset's metadata gives one (the CLI passes
// eval::ScenePushers, which reads the generator settings), or nothing.
using PusherOf = std::function<std::optional<Pusher>(const PushRecord&)>;

// Writes one JSON push record per line, each with an extra "info" object (push_index, target,
// steps, target_touched, tipped) and, where `pusher_of` gives one, its "pusher"; writes the
// dataset's metadata to `metadata_out` unless empty.
ConvertReport dataset_to_jsonl(const std::string& dataset, const std::string& jsonl, const std::string& metadata_out,
                               const PusherOf& pusher_of = {});

// Reads JSON push records into a dataset with the metadata JSON in `metadata_in` (a default naming
// the source if empty). Records without "scene" become one scene each (numbered by line); records
// without "info" get push_index counted within their scene, the target nearest the endpoint,
// steps 0, target_touched false and tipped from the poses. Object names and pushers are not kept
// (counted in the report).
ConvertReport jsonl_to_dataset(const std::string& jsonl, const std::string& dataset, const std::string& metadata_in);

// True if the file starts with the .pgnd magic bytes.
bool looks_like_dataset(const std::string& path);

}  // namespace pushgn::data
