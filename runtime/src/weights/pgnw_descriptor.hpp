// The architecture descriptor block of a .pgnw file.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "pushgn/model.hpp"

namespace pushgn::pgnw {

// Encodes `arch` as the descriptor block.
std::vector<std::byte> encode_descriptor(const Architecture& arch);
// Decodes and validates a descriptor block; throws Error naming the problem.
Architecture decode_descriptor(std::span<const std::byte> block);

}  // namespace pushgn::pgnw
