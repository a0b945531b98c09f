// The --cone option of every command that simulates: MuJoCo's friction cones by name.
#pragma once

#include <string>

#include "args.hpp"

namespace pushgn::cli {

// "elliptic" (true) or "pyramidal" (false); throws UsageError naming anything else.
inline bool parse_cone_option(const std::string& value) {
  if (value != "pyramidal" && value != "elliptic") {
    throw UsageError{"--cone expects pyramidal or elliptic, got '" + value + "'"};
  }
  return value == "elliptic";
}

}  // namespace pushgn::cli
