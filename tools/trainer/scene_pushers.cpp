// Pushers of recorded scenes from the generator settings in a dataset's metadata.
#include "scene_pushers.hpp"

#include "nlohmann/json.hpp"
#include "scene_generator.hpp"

namespace pushgn::eval {

ScenePushers::ScenePushers(const std::string& metadata_json, const std::string& source) : source_(source) {
  const nlohmann::json j = nlohmann::json::parse(metadata_json, nullptr, false);
  if (!j.is_object() || !j.contains("seed") || !j.contains("pushes_per_scene")) {
    throw Error(source +
                ": no generator settings in its metadata, so the pusher of its pushes is unknown (a model "
                "with pusher inputs needs data written by pushgn datagen)");
  }
  try {
    config_ = datagen::config_from_metadata(metadata_json);
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  per_scene_ = config_.randomization.pusher_width || config_.randomization.pusher_depth;
  last_ = {config_.pusher.width, config_.pusher.depth};
}

PusherSize ScenePushers::of(const PushRecord& record) {
  if (!per_scene_) return last_;
  if (record.scene_id < 0) {
    throw Error(source_ + ": a push record without a scene id in randomised data: its pusher is unknown");
  }
  if (last_scene_ != record.scene_id) {
    try {
      const datagen::ScenePhysics p =
          datagen::recorded_scene_physics(config_, static_cast<std::uint64_t>(record.scene_id), record.before.objects);
      last_ = {p.pusher.width, p.pusher.depth};
    } catch (const Error& e) {
      throw Error(source_ + ": " + e.what());
    }
    last_scene_ = record.scene_id;
  }
  return last_;
}

}  // namespace pushgn::eval
