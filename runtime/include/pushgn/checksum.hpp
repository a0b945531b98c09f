// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) used by the weight and dataset formats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// Continues a CRC-32 over `bytes`; start with crc = 0.
std::uint32_t crc32(std::span<const std::byte> bytes, std::uint32_t crc = 0);

}  // namespace pushgn
#pragma GCC visibility pop
