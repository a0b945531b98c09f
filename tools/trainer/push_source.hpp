// Push records from a binary dataset (.pgnd) or a JSON Lines file (.jsonl), optionally one split.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "dataset/dataset.hpp"
#include "pushgn/io.hpp"
#include "pushgn/types.hpp"

namespace pushgn::eval {

// Streams the push records of one file, in file order, keeping those of the chosen split.
// Files ending in .jsonl or .json are JSON Lines push records; anything else is read as .pgnd.
class PushSource {
 public:
  // Opens `path`; with a split, only pushes of scenes in that split are returned (JSON Lines
  // records then need their "scene" key). With data::OpenMode::allow_unfinished a dataset whose
  // generation is still running (or was interrupted) is read up to its last complete record.
  // Throws Error if the file cannot be read.
  PushSource(const std::string& path, std::optional<data::Split> split,
             data::OpenMode mode = data::OpenMode::finished_only);
  ~PushSource();
  // Next record of the split into `record`; false at the end. Throws Error on a bad record.
  bool next(PushRecord& record);
  // False for a dataset whose writer has not finished it.
  bool finished() const { return !dataset_ || dataset_->finished(); }
  // The line of the JSON Lines record next() returned last (0 for a dataset), for errors.
  long long line() const { return jsonl_ ? jsonl_->line() : 0; }
  // The file's metadata JSON ("{}" for JSON Lines).
  const std::string& metadata_json() const { return metadata_; }

 private:
  std::string path_;
  std::optional<data::Split> split_;
  std::unique_ptr<data::Reader> dataset_;
  std::unique_ptr<PushRecordReader> jsonl_;
  std::string metadata_ = "{}";
  data::Sample sample_;
};

// N push records of one split spread evenly over it (every (available / N)-th, file order): the
// benchmarks' way to re-simulate a fixed number of pushes from anywhere in the split. Counts the
// split once on construction; throws Error when it holds no push.
class SpreadPushes {
 public:
  SpreadPushes(const std::string& path, std::optional<data::Split> split, long long wanted);
  // How many records next() returns: min(wanted, pushes in the split).
  long long size() const { return size_; }
  // The next chosen record; false after size() of them.
  bool next(PushRecord& record);
  // Position in the split of the record next() returned last (0-based).
  long long index() const { return index_ - 1; }
  const std::string& metadata_json() const { return source_.metadata_json(); }

 private:
  PushSource source_;
  long long available_ = 0, size_ = 0, index_ = 0, done_ = 0;
};

// Parses a --split value: "train", "validation", "test", or "all" (no filter).
std::optional<data::Split> parse_split_option(const std::string& name);

}  // namespace pushgn::eval
