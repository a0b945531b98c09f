// The .pgnd byte layout (docs/dataset-format.md): header, metadata, framed push records.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dataset/dataset.hpp"

namespace pushgn::data::detail {

inline constexpr std::array<unsigned char, 8> kMagic = {'P', 'G', 'N', 'D', 0x0D, 0x0A, 0x1A, 0x0A};
inline constexpr std::uint32_t kOldestFormatVersion = 1;
inline constexpr std::size_t kHeaderBytes = 64;
inline constexpr std::uint32_t kMaxMetadataBytes = 1u << 20;
inline constexpr std::uint32_t kMaxObjects = 1024;
inline constexpr std::size_t kFramingBytes = 8;  // length before, CRC after
inline constexpr std::uint32_t kFlagTargetTouched = 1u << 0;
inline constexpr std::uint32_t kFlagTipped = 1u << 1;
inline constexpr std::uint32_t kFlagUnsettled = 1u << 2;  // version 2
// Object flags (version 2).
inline constexpr std::uint32_t kObjectMaterialKnown = 1u << 0;
inline constexpr std::uint32_t kObjectUnsettled = 1u << 1;
inline constexpr std::uint32_t kObjectVelocityKnown = 1u << 2;

// The record layout of a format version: fixed payload part (ids, counts, flags, d, e; version 2
// also the pusher) and bytes per object (version 1: 27 doubles; 2: shape, flags, those 27, six
// velocities, friction, density, mass).
struct RecordLayout {
  std::size_t fixed_bytes = 80;
  std::size_t object_bytes = 216;
  std::size_t max_payload_bytes() const { return fixed_bytes + kMaxObjects * object_bytes; }
};
// The layout of `version` (1 or 2).
RecordLayout record_layout(std::uint32_t version);

struct Header {
  std::uint32_t version = 2;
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

// Checks a sample can be stored in format `version` (object counts, finite values, rotations,
// target, shapes, material, velocities); `where` prefixes errors.
void validate_sample(const Sample& sample, const std::string& where, std::uint32_t version);
// Appends the framed record (length, payload, CRC) of a validated sample in format `version`.
void encode_record(const Sample& sample, std::vector<std::byte>& out, std::uint32_t version);
// Object count implied by a payload length; throws Error if no count fits.
std::uint32_t objects_in_payload(std::uint32_t payload_bytes, const std::string& where, std::uint32_t version);
// Decodes and validates a payload whose CRC matched.
void decode_payload(std::span<const std::byte> payload, Sample& sample, const std::string& where,
                    std::uint32_t version);

}  // namespace pushgn::data::detail
