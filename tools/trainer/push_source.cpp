// Opening .pgnd and .jsonl files behind one interface, with the split by scene.
#include "trainer/push_source.hpp"

#include <algorithm>

#include "pushgn/io.hpp"

namespace pushgn::eval {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

PushSource::PushSource(const std::string& path, std::optional<data::Split> split, data::OpenMode mode)
    : path_(path), split_(split) {
  if (ends_with(path, ".jsonl") || ends_with(path, ".json")) {
    jsonl_ = std::make_unique<PushRecordReader>(path);
  } else {
    dataset_ = std::make_unique<data::Reader>(path, mode);
    metadata_ = dataset_->metadata_json();
  }
}

PushSource::~PushSource() = default;

bool PushSource::next(PushRecord& record) {
  for (;;) {
    if (dataset_) {
      if (!dataset_->next(sample_)) return false;
      if (split_ && data::split_of_scene(sample_.info.scene) != *split_) continue;
      record = std::move(sample_.record);
      return true;
    }
    if (!jsonl_->next(record)) return false;
    if (!split_) return true;
    if (record.scene_id < 0) {
      throw Error(path_ + ":" + std::to_string(jsonl_->line()) +
                  ": record has no \"scene\" id, which choosing a split needs (use --split all)");
    }
    if (data::split_of_scene(static_cast<std::uint64_t>(record.scene_id)) == *split_) return true;
  }
}

SpreadPushes::SpreadPushes(const std::string& path, std::optional<data::Split> split, long long wanted)
    : source_(path, split) {
  PushRecord record;
  for (PushSource count(path, split); count.next(record);) ++available_;
  if (available_ == 0) {
    throw Error(std::string("no pushes in split '") + (split ? data::split_name(*split) : "all") + "' of " + path);
  }
  size_ = std::min(wanted, available_);
}

bool SpreadPushes::next(PushRecord& record) {
  while (done_ < size_ && source_.next(record)) {
    if (index_++ * size_ / available_ != done_) continue;
    ++done_;
    return true;
  }
  return false;
}

std::optional<data::Split> parse_split_option(const std::string& name) {
  if (name == "all") return std::nullopt;
  return data::parse_split(name);
}

}  // namespace pushgn::eval
