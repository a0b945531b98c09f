// Pushers of recorded pushes: the record's own, the caller's option, the generator settings.
#include "trainer/scene_pushers.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "datagen/recorded_physics.hpp"
#include "nlohmann/json.hpp"

namespace pushgn::eval {
namespace {

constexpr double kSameSize = 1e-6;  // m: two sources agree on a pusher within a micrometre

bool same(const Pusher& a, const Pusher& b) {
  return std::abs(a.width - b.width) <= kSameSize && std::abs(a.depth - b.depth) <= kSameSize;
}

// Seven digits: two sizes in [0.001, 1] m that differ by more than kSameSize print differently.
std::string text(const Pusher& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.7g x %.7g m", p.width, p.depth);
  return buf;
}

}  // namespace

ScenePushers::ScenePushers(const std::string& metadata_json, const std::string& source, std::optional<Pusher> option,
                           std::string option_name)
    : source_(source), option_(option), option_name_(std::move(option_name)) {
  if (option_) validate_pusher(*option_, option_name_.empty() ? "pusher" : option_name_.c_str());
  const nlohmann::json j = nlohmann::json::parse(metadata_json, nullptr, false);
  if (!j.is_object() || !j.contains("seed") || !j.contains("pushes_per_scene")) return;  // no generator settings
  try {
    config_ = datagen::config_from_metadata(metadata_json);
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  per_scene_ = config_->randomization.pusher_width || config_->randomization.pusher_depth;
  last_ = {config_->pusher.width, config_->pusher.depth};
  if (option_ && !per_scene_ && !same(*option_, last_)) {
    throw Error(source + ": " + option_name_ + " " + text(*option_) + " differs from the generator settings' " +
                text(last_));
  }
}

std::string ScenePushers::where(long long line) const {
  return line > 0 ? source_ + ":" + std::to_string(line) : source_;
}

std::optional<Pusher> ScenePushers::recorded(const PushRecord& record, long long line) {
  if (!config_) return std::nullopt;
  if (!per_scene_) return last_;
  if (record.scene_id < 0) {
    throw Error(where(line) + ": a push record without a scene id in randomised data: its pusher is unknown");
  }
  if (last_scene_ != record.scene_id) {
    try {
      const datagen::ScenePhysics p =
          datagen::recorded_scene_physics(*config_, static_cast<std::uint64_t>(record.scene_id), record.before.objects);
      last_ = {p.pusher.width, p.pusher.depth};
    } catch (const Error& e) {
      throw Error(where(line) + ": " + e.what());
    }
    last_scene_ = record.scene_id;
  }
  return last_;
}

std::optional<Pusher> ScenePushers::find(const PushRecord& record, long long line) {
  const std::optional<Pusher> settings = recorded(record, line);
  const auto settings_text = [&] {
    return "the generator settings' " + text(*settings) +
           (per_scene_ ? " of scene " + std::to_string(record.scene_id) : std::string());
  };
  if (record.pusher) {  // the option is for records without their own
    if (settings && !same(*record.pusher, *settings)) {
      throw Error(where(line) + ": pusher: the record's " + text(*record.pusher) + " differs from " + settings_text());
    }
    return record.pusher;
  }
  if (option_) {
    if (settings && !same(*option_, *settings)) {
      throw Error(where(line) + ": " + option_name_ + " " + text(*option_) + " differs from " + settings_text());
    }
    return option_;
  }
  return settings;
}

Pusher ScenePushers::of(const PushRecord& record, long long line) {
  if (const std::optional<Pusher> p = find(record, line)) return *p;
  throw Error(where(line) + ": the pusher of this push is unknown: the record has no \"pusher\"" +
              (option_name_.empty() ? std::string(",") : ", no " + option_name_ + " was given") +
              " and the metadata holds no generator settings (a model with pusher inputs needs it; "
              "docs/json-formats.md, \"The pusher of a push\")");
}

}  // namespace pushgn::eval
