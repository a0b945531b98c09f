// The .pgnd byte layout (docs/dataset-format.md): header, metadata, framed push records.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dataset.hpp"

namespace pushgn::data::detail {

inline constexpr std::array<unsigned char, 8> kMagic = {'P', 'G', 'N', 'D', 0x0D, 0x0A, 0x1A, 0x0A};
inline constexpr std::uint32_t kFormatVersion = 1;
inline constexpr std::size_t kHeaderBytes = 64;
inline constexpr std::uint32_t kMaxMetadataBytes = 1u << 20;
inline constexpr std::uint32_t kMaxObjects = 1024;
inline constexpr std::size_t kPayloadFixedBytes = 80;  // ids, counts, flags, d, e
inline constexpr std::size_t kObjectBytes = 216;       // 27 doubles
inline constexpr std::size_t kFramingBytes = 8;        // length before, CRC after
inline constexpr std::size_t kMaxPayloadBytes = kPayloadFixedBytes + kMaxObjects * kObjectBytes;
inline constexpr std::uint32_t kFlagTargetTouched = 1u << 0;
inline constexpr std::uint32_t kFlagTipped = 1u << 1;

struct Header {
  bool finished = false;
  std::uint32_t metadata_bytes = 0;
  std::uint32_t metadata_crc = 0;
  std::uint64_t pushes = 0;
  std::uint64_t scenes = 0;
  std::uint64_t record_bytes = 0;
};

// The 64 header bytes, header CRC included.
std::array<std::byte, kHeaderBytes> encode_header(const Header& header);
// Checks magic, version and header CRC; throws Error naming `path` and the problem.
Header decode_header(std::span<const std::byte, kHeaderBytes> bytes, const std::string& path);

// Checks a sample can be stored (object counts, finite values, rotations, target); `where` prefixes errors.
void validate_sample(const Sample& sample, const std::string& where);
// Appends the framed record (length, payload, CRC) of a validated sample.
void encode_record(const Sample& sample, std::vector<std::byte>& out);
// Object count implied by a payload length; throws Error if no count fits.
std::uint32_t objects_in_payload(std::uint32_t payload_bytes, const std::string& where);
// Decodes and validates a payload whose CRC matched.
void decode_payload(std::span<const std::byte> payload, Sample& sample, const std::string& where);

}  // namespace pushgn::data::detail
