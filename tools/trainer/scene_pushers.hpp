// The pusher of each recorded push, for models with pusher inputs (docs/model.md, "Pusher inputs").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "config.hpp"
#include "pushgn/types.hpp"

namespace pushgn::eval {

// Reads a dataset's generator settings once and answers, per push record, the pusher its scene
// was simulated with: the fixed pusher, or the scene's own draw under domain randomisation
// (datagen::recorded_scene_physics). Remembers the last scene, so a scene's pushes in a row cost
// one lookup.
class ScenePushers {
 public:
  // From a dataset's metadata JSON; `source` names the file in errors. Throws Error when the
  // metadata holds no generator settings (e.g. JSON Lines records): their pusher is unknown.
  ScenePushers(const std::string& metadata_json, const std::string& source);
  // The pusher of `record`'s scene; throws Error for a record without a scene id (randomised data).
  PusherSize of(const PushRecord& record);

 private:
  std::string source_;
  datagen::GeneratorConfig config_;
  bool per_scene_ = false;
  std::optional<long long> last_scene_;
  PusherSize last_{};
};

}  // namespace pushgn::eval
