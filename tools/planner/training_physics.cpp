// Reading the training data's physics back from a model's metadata (pushgn-train writes it).
#include "training_physics.hpp"

#include <nlohmann/json.hpp>

#include "pushgn/types.hpp"

namespace pushgn::cli {

std::optional<bool> trained_on_elliptic_cones(const std::string& weights_metadata_json) {
  const nlohmann::json meta = nlohmann::json::parse(weights_metadata_json, nullptr, false);
  if (!meta.is_object() || !meta.contains("data") || !meta["data"].is_array() || meta["data"].empty()) {
    return std::nullopt;
  }
  std::optional<bool> elliptic;
  for (const nlohmann::json& file : meta["data"]) {
    // Data without recorded generator settings predates the cone record: pyramidal.
    const bool e = file.is_object() && file.contains("metadata") && file["metadata"].is_object() &&
                   datagen::config_from_metadata(file["metadata"].dump()).physics.elliptic_cones;
    if (elliptic && *elliptic != e) throw Error("model metadata: its training files mix friction cones");
    elliptic = e;
  }
  return elliptic;
}

}  // namespace pushgn::cli
