// One line naming a dataset's physics, for datastats and info.
#pragma once

#include <string>

#include "datagen/config.hpp"

namespace pushgn::cli {

// "elliptic cones, friction 0.6, density 400 kg/m^3, pusher 0.03 x 0.08 m" with randomised
// values as ranges.
std::string physics_text(const datagen::GeneratorConfig& c);

}  // namespace pushgn::cli
