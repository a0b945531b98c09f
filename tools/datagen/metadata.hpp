// A generation's metadata as written into its dataset (docs/datagen.md, "Metadata"). In the
// simulating library (pushgn_datagen) because it records the MuJoCo version; reading it back,
// config_from_metadata, is in config.hpp and needs no MuJoCo.
#pragma once

#include <string>

#include "datagen/config.hpp"

namespace pushgn::datagen {

// The dataset metadata: a canonical JSON object (sorted keys), so equal settings give equal bytes.
// The "shard" member is present only for a real shard (count > 1).
std::string metadata_json(const GeneratorConfig& config, const Shard& shard);

}  // namespace pushgn::datagen
