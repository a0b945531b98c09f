// The pusher of each recorded push, for models with pusher inputs (docs/model.md, "Pusher inputs";
// the precedence is docs/json-formats.md, "The pusher of a push").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "datagen/config.hpp"
#include "pushgn/types.hpp"

namespace pushgn::eval {

// Answers, per push record, the pusher that made it: the record's own "pusher", else the caller's
// option, else the dataset's generator settings (the fixed pusher, or the scene's own draw under
// domain randomisation, datagen::recorded_scene_physics). The generator settings describe every
// push of their file, so the record's pusher or the option must agree with them. Reads them once
// and remembers the last scene, so a scene's pushes in a row cost one lookup.
class ScenePushers {
 public:
  // From a dataset's metadata JSON (with or without generator settings: JSON Lines have none) and
  // the caller's option, named `option_name` in errors (e.g. "--pusher"); `source` names the file
  // in errors. Throws Error for an option outside validate_pusher's range, unreadable generator
  // settings, or an option that differs from their fixed pusher.
  ScenePushers(const std::string& metadata_json, const std::string& source, std::optional<Pusher> option = std::nullopt,
               std::string option_name = "");
  // The pusher of `record`; `line` is its line in a JSON Lines file for errors (0: none). Throws
  // Error when no source gives one, when the record's or the option differs from the generator
  // settings', or for a record without a scene id in data whose pusher is drawn per scene.
  Pusher of(const PushRecord& record, long long line = 0);
  // The same, but nothing where no source gives one (read_dataset: the pusher where it is known).
  std::optional<Pusher> find(const PushRecord& record, long long line = 0);

 private:
  std::optional<Pusher> recorded(const PushRecord& record, long long line);
  std::string where(long long line) const;

  std::string source_;
  std::optional<Pusher> option_;
  std::string option_name_;
  std::optional<datagen::GeneratorConfig> config_;  // empty without generator settings
  bool per_scene_ = false;
  std::optional<long long> last_scene_;
  Pusher last_{};
};

}  // namespace pushgn::eval
