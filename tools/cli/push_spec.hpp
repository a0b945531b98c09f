// Parsing the --push "dx,dy,dz;ex,ey,ez" argument.
#pragma once

#include <string>

#include "pushgn/types.hpp"

namespace pushgn::cli {

// Parses "dx,dy,dz;ex,ey,ez" (direction; endpoint); throws UsageError on bad text.
Push parse_push_spec(const std::string& text);

}  // namespace pushgn::cli
