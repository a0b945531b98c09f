// The physics a model was trained on, so that MuJoCo checks of the model use the same.
#pragma once

#include <optional>
#include <string>

#include "datagen/config.hpp"

namespace pushgn::cli {

// Friction cones of a model's training data, from its weight metadata: the cone pushgn-train
// recorded from the data's generator settings; pyramidal for a trained model that predates the
// record (all data before the elliptic default was pyramidal); nullopt for an untrained model.
// Throws Error if the training files disagree.
std::optional<bool> trained_on_elliptic_cones(const std::string& weights_metadata_json);

}  // namespace pushgn::cli
