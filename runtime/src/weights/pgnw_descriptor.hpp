// The architecture descriptor block of a .pgnw file.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "pushgn/model.hpp"

namespace pushgn::pgnw {

// The lowest format version that can hold `arch`.
std::uint32_t format_version(const Architecture& arch);
// Encodes `arch` as the descriptor block of format_version(arch).
std::vector<std::byte> encode_descriptor(const Architecture& arch);
// Decodes and validates a descriptor block of format `version`; throws Error naming the problem.
Architecture decode_descriptor(std::span<const std::byte> block, std::uint32_t version);

}  // namespace pushgn::pgnw
