// The .pgnc writer and reader (docs/checkpoint-format.md).
#include "trainer/native/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "pushgn/byte_io.hpp"
#include "pushgn/checksum.hpp"
#include "trainer/native/network.hpp"

namespace pushgn::train::native {
namespace {

constexpr char kMagic[4] = {'P', 'G', 'N', 'C'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kHeaderSize = 64;
constexpr std::uint32_t kProgressSize = 128;
constexpr std::uint32_t kCrcOffset = 16;
constexpr std::uint32_t kScalarFp32 = 1;
constexpr std::size_t kAlign = 64;
constexpr std::uint32_t kMaxBlock = 1u << 20;  // descriptor and settings: at most 1 MiB each

std::size_t aligned(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

// The normalisation arrays in file order, with the lengths the architecture gives them.
template <class N>
auto norm_arrays(N& n, const Architecture& a) {
  using V = std::conditional_t<std::is_const_v<N>, const std::vector<float>, std::vector<float>>;
  struct {
    V* arrays[8];
    std::size_t lengths[8];
  } out{{&n.node_in.mean, &n.node_in.std, &n.edge_in.mean, &n.edge_in.std, &n.node_out.mean, &n.node_out.std,
         &n.edge_out.mean, &n.edge_out.std},
        {std::size_t(a.node_in), std::size_t(a.node_in), std::size_t(a.edge_in), std::size_t(a.edge_in),
         std::size_t(a.node_out), std::size_t(a.node_out), std::size_t(a.edge_out), std::size_t(a.edge_out)}};
  return out;
}

void write_progress(ByteWriter& w, const RunProgress& p, std::uint64_t seed) {
  const std::size_t start = w.bytes().size();
  w.u32(static_cast<std::uint32_t>(p.epoch));
  w.u32(0);
  w.u64(static_cast<std::uint64_t>(p.step_in_epoch));
  w.u64(static_cast<std::uint64_t>(p.step));
  w.f64(p.train_seconds);
  w.f64(p.best.loss);
  w.f64(p.best.position_cm);
  w.f64(p.best.orientation_deg);
  w.u64(static_cast<std::uint64_t>(p.best_step));
  w.u32(p.data_checksum);
  w.u32(p.validation_checksum);
  w.u64(seed);
  w.u32(static_cast<std::uint32_t>(p.trained_objects.min));
  w.u32(static_cast<std::uint32_t>(p.trained_objects.max));
  w.pad_to(start + kProgressSize);
}

void write_floats(ByteWriter& w, const std::vector<float>& v) {
  w.pad_to(aligned(w.bytes().size()));
  for (float x : v) w.f32(x);
}

// Reads n floats at the next 64-byte boundary; every one must be finite.
void read_floats(ByteReader& r, std::vector<float>& out, std::size_t n, const std::string& what) {
  r.skip_to(aligned(r.position()));
  if (r.remaining() / 4 < n) r.raw(n * 4);  // throws "truncated" before anything is allocated
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = r.f32();
    if (!std::isfinite(out[i])) throw Error(what + "[" + std::to_string(i) + "] is not finite");
  }
}

}  // namespace

std::vector<std::byte> serialize_checkpoint(const Checkpoint& c) {
  const ArchitectureBlock descriptor = encode_architecture(c.arch);
  const ParameterLayout layout = parameter_layout(c.arch);
  auto check = [](const std::vector<float>& v, std::size_t n, const char* what) {
    if (v.size() != n) {
      throw Error(std::string("checkpoint: ") + what + " has " + std::to_string(v.size()) +
                  " values, the architecture " + std::to_string(n));
    }
  };
  check(c.parameters, layout.parameters, "parameters");
  check(c.running_statistics, layout.running_statistics, "running statistics");
  check(c.adam_first, layout.parameters, "Adam first moments");
  check(c.adam_second, layout.parameters, "Adam second moments");
  const auto norm = norm_arrays(c.norm, c.arch);
  for (int k = 0; k < 8; ++k) check(*norm.arrays[k], norm.lengths[k], "normalisation");
  if (descriptor.bytes.size() > kMaxBlock || c.settings_json.size() > kMaxBlock)
    throw Error("checkpoint: descriptor or settings over 1 MiB");

  ByteWriter w;
  w.u32(std::uint32_t('P') | std::uint32_t('G') << 8 | std::uint32_t('N') << 16 | std::uint32_t('C') << 24);  // kMagic
  w.u32(kVersion);
  w.u64(0);  // file size, set below
  w.u32(0);  // CRC, set below
  w.u32(kHeaderSize);
  w.u32(static_cast<std::uint32_t>(descriptor.bytes.size()));
  w.u32(static_cast<std::uint32_t>(c.settings_json.size()));
  w.u64(layout.parameters);
  w.u64(layout.running_statistics);
  w.u32(kScalarFp32);
  w.u32(kProgressSize);
  w.u32(descriptor.format_version);
  w.u32(0);
  w.raw(descriptor.bytes);
  w.raw(std::as_bytes(std::span(c.settings_json)));
  w.pad_to(aligned(w.bytes().size()));
  write_progress(w, c.progress, c.seed);
  for (int k = 0; k < 8; ++k) write_floats(w, *norm.arrays[k]);
  for (const auto* v : {&c.parameters, &c.running_statistics, &c.adam_first, &c.adam_second}) write_floats(w, *v);
  w.pad_to(aligned(w.bytes().size()));

  std::vector<std::byte>& bytes = w.bytes();
  const std::uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) bytes[8 + i] = static_cast<std::byte>(size >> (8 * i));
  const std::uint32_t crc = crc32(bytes);
  for (int i = 0; i < 4; ++i) bytes[kCrcOffset + i] = static_cast<std::byte>(crc >> (8 * i));
  return std::move(bytes);
}

Checkpoint parse_checkpoint(std::span<const std::byte> bytes, const std::string& source) {
  const std::string what = source + ": checkpoint";
  if (bytes.size() < kHeaderSize) {
    throw Error(what + ": truncated (" + std::to_string(bytes.size()) + " bytes, the header alone is 64)");
  }
  if (std::memcmp(bytes.data(), kMagic, 4) != 0) throw Error(what + ": not a .pgnc file (bad magic)");
  ByteReader h(bytes.subspan(4, kHeaderSize - 4), what);
  const std::uint32_t version = h.u32();
  if (version != kVersion) {
    throw Error(what + ": format version " + std::to_string(version) + " (this build reads version 1)");
  }
  const std::uint64_t file_size = h.u64();
  const std::uint32_t stored_crc = h.u32();
  const std::uint32_t header_size = h.u32(), descriptor_size = h.u32(), settings_size = h.u32();
  const std::uint64_t parameters = h.u64(), running = h.u64();
  const std::uint32_t scalar = h.u32(), progress_size = h.u32(), descriptor_version = h.u32();
  if (header_size != kHeaderSize) throw Error(what + ": header size " + std::to_string(header_size) + ", expected 64");
  if (file_size != bytes.size()) {
    throw Error(what + ": header says " + std::to_string(file_size) + " bytes, the file has " +
                std::to_string(bytes.size()) + " (truncated or appended to)");
  }
  std::vector<std::byte> zeroed_crc(4, std::byte{0});
  std::uint32_t crc = crc32(bytes.subspan(0, kCrcOffset));
  crc = crc32(zeroed_crc, crc);
  crc = crc32(bytes.subspan(kCrcOffset + 4), crc);
  if (crc != stored_crc) throw Error(what + ": CRC-32 mismatch (the file is corrupt)");
  if (descriptor_size > kMaxBlock || settings_size > kMaxBlock)
    throw Error(what + ": descriptor or settings size over 1 MiB");
  if (scalar != kScalarFp32) throw Error(what + ": scalar type " + std::to_string(scalar) + " (1 = fp32 expected)");
  if (progress_size != kProgressSize)
    throw Error(what + ": progress block of " + std::to_string(progress_size) + " bytes, expected 128");

  Checkpoint c;
  ByteReader r(bytes, what);
  r.skip_to(kHeaderSize);
  const std::span<const std::byte> descriptor = r.raw(descriptor_size);
  try {
    c.arch = decode_architecture(descriptor, descriptor_version);
  } catch (const Error& e) {
    throw Error(what + ": " + e.what());
  }
  const std::span<const std::byte> settings = r.raw(settings_size);
  c.settings_json.assign(reinterpret_cast<const char*>(settings.data()), settings.size());
  if (!nlohmann::json::parse(c.settings_json, nullptr, false).is_object())
    throw Error(what + ": settings are not a JSON object");
  const ParameterLayout layout = parameter_layout(c.arch);
  if (parameters != layout.parameters || running != layout.running_statistics) {
    throw Error(what + ": " + std::to_string(parameters) + " parameters and " + std::to_string(running) +
                " running statistics, the architecture has " + std::to_string(layout.parameters) + " and " +
                std::to_string(layout.running_statistics));
  }

  r.skip_to(aligned(r.position()));
  const std::size_t progress_start = r.position();
  RunProgress& p = c.progress;
  p.epoch = static_cast<int>(r.u32());
  r.u32();
  p.step_in_epoch = static_cast<std::int64_t>(r.u64());
  p.step = static_cast<std::int64_t>(r.u64());
  p.train_seconds = r.f64();
  p.best.loss = r.f64();
  p.best.position_cm = r.f64();
  p.best.orientation_deg = r.f64();
  p.best_step = static_cast<std::int64_t>(r.u64());
  p.data_checksum = r.u32();
  p.validation_checksum = r.u32();
  c.seed = r.u64();
  const std::uint32_t objects_min = r.u32(), objects_max = r.u32();  // 0, 0: a checkpoint from before they were kept
  if (objects_min > objects_max || objects_max > static_cast<std::uint32_t>(kMaxTrainedObjects) ||
      (objects_min == 0) != (objects_max == 0)) {
    throw Error(what + ": trained object counts " + std::to_string(objects_min) + "-" + std::to_string(objects_max) +
                " must be 0-0 (unknown) or satisfy 1 <= min <= max <= " + std::to_string(kMaxTrainedObjects));
  }
  p.trained_objects = {static_cast<int>(objects_min), static_cast<int>(objects_max)};
  if (p.epoch < 0 || p.step < 0 || p.step_in_epoch < 0 || p.step_in_epoch > p.step || p.best_step < -1 ||
      p.best_step > p.step) {
    throw Error(what + ": inconsistent progress (epoch " + std::to_string(p.epoch) + ", step " +
                std::to_string(p.step) + ", step in epoch " + std::to_string(p.step_in_epoch) + ", best step " +
                std::to_string(p.best_step) + ")");
  }
  if (!(p.train_seconds >= 0) || !std::isfinite(p.train_seconds) || !(p.best.loss >= 0) ||
      !std::isfinite(p.best.position_cm) || !std::isfinite(p.best.orientation_deg)) {
    throw Error(what + ": progress holds a negative or non-finite time or validation figure");
  }
  if (p.best_step < 0 && p.best.loss != std::numeric_limits<double>::infinity())
    throw Error(what + ": a best validation loss without its step");
  r.skip_to(progress_start + kProgressSize);

  const auto norm = norm_arrays(c.norm, c.arch);
  const char* norm_names[8] = {"node_in mean",  "node_in std",  "edge_in mean",  "edge_in std",
                               "node_out mean", "node_out std", "edge_out mean", "edge_out std"};
  for (int k = 0; k < 8; ++k) {
    read_floats(r, *norm.arrays[k], norm.lengths[k], what + ": " + norm_names[k]);
    if (k % 2 == 1) {
      for (float s : *norm.arrays[k])
        if (!(s > 0)) throw Error(what + ": " + norm_names[k] + " holds a non-positive standard deviation");
    }
  }
  read_floats(r, c.parameters, layout.parameters, what + ": parameters");
  read_floats(r, c.running_statistics, layout.running_statistics, what + ": running statistics");
  read_floats(r, c.adam_first, layout.parameters, what + ": Adam first moments");
  read_floats(r, c.adam_second, layout.parameters, what + ": Adam second moments");
  for (float v : c.adam_second)
    if (v < 0) throw Error(what + ": a negative Adam second moment");
  r.skip_to(aligned(r.position()));
  if (r.remaining() != 0) throw Error(what + ": " + std::to_string(r.remaining()) + " bytes after the last array");
  return c;
}

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  const std::vector<std::byte> bytes = serialize_checkpoint(checkpoint);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw Error(tmp + ": cannot write the checkpoint");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);  // atomic: a crash leaves the previous checkpoint
  if (ec) throw Error(path + ": cannot replace the checkpoint (" + ec.message() + ")");
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open the checkpoint");
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path + ": cannot read the checkpoint");
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) throw Error(path + ": cannot read the checkpoint");
  return parse_checkpoint(bytes, path);
}

}  // namespace pushgn::train::native
