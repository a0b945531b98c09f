// Streaming .pgnd writer: header marked unfinished until close() writes the counts.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "dataset/dataset.hpp"
#include "format.hpp"
#include "pushgn/checksum.hpp"

namespace pushgn::data {

using detail::Header;

namespace {

constexpr std::size_t kFlushBytes = 1u << 20;

std::string errno_text() { return std::strerror(errno); }

}  // namespace

struct Writer::Impl {
  std::string path;
  std::FILE* file = nullptr;
  Header header;  // counts so far; finished stays false until close()
  std::vector<std::byte> buffer;
  std::optional<std::uint64_t> last_scene;

  ~Impl() {
    if (!file) return;
    // Left unfinished (no close()): readers reject it, a resume continues after its last whole record.
    if (!buffer.empty()) (void)std::fwrite(buffer.data(), 1, buffer.size(), file);
    std::fclose(file);
  }

  void write_at(long offset, std::span<const std::byte> bytes) {
    if (std::fseek(file, offset, SEEK_SET) != 0 || std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size()) {
      throw Error(path + ": write failed: " + errno_text());
    }
  }

  void sync() {
    if (std::fflush(file) != 0 || ::fsync(fileno(file)) != 0) throw Error(path + ": write failed: " + errno_text());
  }

  void flush_buffer() {
    if (buffer.empty()) return;
    if (std::fwrite(buffer.data(), 1, buffer.size(), file) != buffer.size())
      throw Error(path + ": write failed: " + errno_text());
    buffer.clear();
  }
};

Writer::Writer(const std::string& path, const std::string& metadata_json, std::uint32_t version)
    : impl_(std::make_unique<Impl>()) {
  if (version < detail::kOldestFormatVersion || version > kLatestFormatVersion)
    throw Error(path + ": cannot write dataset format version " + std::to_string(version));
  impl_->header.version = version;
  const auto meta = nlohmann::json::parse(metadata_json, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) throw Error(path + ": dataset metadata must be a JSON object");
  if (metadata_json.size() > detail::kMaxMetadataBytes) throw Error(path + ": dataset metadata exceeds 1 MiB");
  impl_->path = path;
  impl_->file = std::fopen(path.c_str(), "wb");
  if (!impl_->file) throw Error(path + ": cannot create dataset: " + errno_text());
  const auto meta_bytes = std::as_bytes(std::span(metadata_json));
  impl_->header.metadata_bytes = static_cast<std::uint32_t>(meta_bytes.size());
  impl_->header.metadata_crc = crc32(meta_bytes);
  impl_->write_at(0, detail::encode_header(impl_->header));
  impl_->buffer.assign(meta_bytes.begin(), meta_bytes.end());
}

Writer::Writer(const std::string& path, std::uint64_t keep_bytes) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  {
    // Re-read the kept prefix: it fixes the counts and proves keep_bytes is a record boundary.
    Reader reader(path, OpenMode::allow_unfinished);
    impl_->header.version = reader.format_version();
    const auto meta_bytes = std::as_bytes(std::span(reader.metadata_json()));
    impl_->header.metadata_bytes = static_cast<std::uint32_t>(meta_bytes.size());
    impl_->header.metadata_crc = crc32(meta_bytes);
    Sample s;
    while (reader.offset() < keep_bytes && reader.next(s)) {
      ++impl_->header.pushes;
      if (impl_->last_scene != s.info.scene) ++impl_->header.scenes;
      impl_->last_scene = s.info.scene;
    }
    if (reader.offset() != keep_bytes) {
      throw Error(path + ": cannot resume at byte " + std::to_string(keep_bytes) +
                  ": not the end of a complete record");
    }
    impl_->header.record_bytes = keep_bytes - detail::kHeaderBytes - impl_->header.metadata_bytes;
  }
  std::error_code ec;
  std::filesystem::resize_file(path, keep_bytes, ec);
  if (ec) throw Error(path + ": cannot truncate for resuming: " + ec.message());
  impl_->file = std::fopen(path.c_str(), "r+b");
  if (!impl_->file) throw Error(path + ": cannot reopen dataset: " + errno_text());
  Header unfinished = impl_->header;
  unfinished.pushes = unfinished.scenes = unfinished.record_bytes = 0;
  impl_->write_at(0, detail::encode_header(unfinished));
  if (std::fseek(impl_->file, 0, SEEK_END) != 0) throw Error(path + ": seek failed: " + errno_text());
}

Writer::~Writer() = default;

void Writer::write(const Sample& sample) {
  if (!impl_->file) throw Error(impl_->path + ": write after close");
  detail::validate_sample(sample, impl_->path + ": push " + std::to_string(impl_->header.pushes),
                          impl_->header.version);
  const std::size_t before = impl_->buffer.size();
  detail::encode_record(sample, impl_->buffer, impl_->header.version);
  impl_->header.record_bytes += impl_->buffer.size() - before;
  ++impl_->header.pushes;
  if (impl_->last_scene != sample.info.scene) ++impl_->header.scenes;
  impl_->last_scene = sample.info.scene;
  if (impl_->buffer.size() >= kFlushBytes) impl_->flush_buffer();
}

void Writer::close() {
  if (!impl_->file) throw Error(impl_->path + ": closed twice");
  impl_->flush_buffer();
  // The records reach the disk before the header that declares them finished.
  impl_->sync();
  Header finished = impl_->header;
  finished.finished = true;
  impl_->write_at(0, detail::encode_header(finished));
  impl_->sync();
  const int rc = std::fclose(impl_->file);
  impl_->file = nullptr;
  if (rc != 0) throw Error(impl_->path + ": close failed: " + errno_text());
}

}  // namespace pushgn::data
