// Streaming .pgnd reader: one record in memory at a time, every record checked.
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "dataset/dataset.hpp"
#include "format.hpp"
#include "pushgn/byte_io.hpp"
#include "pushgn/checksum.hpp"

namespace pushgn::data {

using detail::Header;

namespace {

constexpr std::size_t kReadBufferBytes = 1u << 20;

}  // namespace

struct Reader::Impl {
  std::string path;
  std::FILE* file = nullptr;
  Header header;
  std::string metadata;
  std::uint64_t file_size = 0;
  std::uint64_t records_start = 0;
  std::uint64_t offset = 0;
  std::uint64_t pushes_read = 0;
  std::uint64_t scenes_read = 0;
  std::optional<std::uint64_t> last_scene;
  bool done = false;
  std::vector<std::byte> payload;

  ~Impl() {
    if (file) std::fclose(file);
  }

  bool read_exact(void* into, std::size_t n) { return std::fread(into, 1, n, file) == n; }

  std::string where() const {
    return path + ": push " + std::to_string(pushes_read) + " (byte " + std::to_string(offset) + ")";
  }

  // A finished file must be intact; an unfinished one simply ends at its first damaged record.
  bool stop(const std::string& message) {
    done = true;
    if (header.finished) throw Error(message);
    return false;
  }

  void open(OpenMode mode) {
    std::error_code ec;
    file_size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(path + ": cannot open dataset: " + ec.message());
    file = std::fopen(path.c_str(), "rb");
    if (!file) throw Error(path + ": cannot open dataset: " + std::strerror(errno));
    std::setvbuf(file, nullptr, _IOFBF, kReadBufferBytes);

    std::array<std::byte, detail::kHeaderBytes> head{};
    const std::size_t got = std::fread(head.data(), 1, head.size(), file);
    if (got < head.size()) {
      const bool magic_prefix =
          std::memcmp(head.data(), detail::kMagic.data(), std::min(got, detail::kMagic.size())) == 0;
      if (got == 0 || !magic_prefix)
        throw Error(path + ": not a pushgn dataset (" + std::to_string(got) + " bytes, no .pgnd header)");
      throw Error(path + ": truncated: " + std::to_string(got) + " bytes, shorter than the 64-byte header");
    }
    header = detail::decode_header(head, path);
    if (!header.finished && mode == OpenMode::finished_only) {
      throw Error(path +
                  ": unfinished dataset: its writer stopped before closing it (an interrupted generation; "
                  "rerun the same datagen command to resume it)");
    }
    records_start = detail::kHeaderBytes + header.metadata_bytes;
    if (file_size < records_start) {
      throw Error(path + ": truncated: " + std::to_string(file_size) + " bytes, the metadata alone needs " +
                  std::to_string(records_start));
    }
    metadata.resize(header.metadata_bytes);
    if (!read_exact(metadata.data(), metadata.size())) throw Error(path + ": read error in the metadata");
    if (crc32(std::as_bytes(std::span(metadata))) != header.metadata_crc)
      throw Error(path + ": metadata checksum mismatch (corrupt file)");
    const auto meta = nlohmann::json::parse(metadata, nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) throw Error(path + ": metadata is not a JSON object");
    if (header.finished) {
      const std::uint64_t expected = records_start + header.record_bytes;
      if (file_size < expected) {
        throw Error(path + ": truncated: the header declares " + std::to_string(expected) + " bytes, the file has " +
                    std::to_string(file_size));
      }
      if (file_size > expected) {
        throw Error(path + ": " + std::to_string(file_size - expected) + " unexpected bytes after the last record");
      }
    }
    offset = records_start;
  }

  bool next(Sample& s) {
    if (done) return false;
    if (header.finished && pushes_read == header.pushes) {
      done = true;
      if (offset != file_size || scenes_read != header.scenes) {
        throw Error(path + ": records do not match the header counts (corrupt file)");
      }
      return false;
    }
    std::array<std::byte, 4> length{};
    if (!read_exact(length.data(), length.size())) {
      if (!header.finished && offset == file_size) return stop("");
      return stop(where() + ": truncated record");
    }
    const std::uint32_t payload_bytes = load_u32(length, 0);
    try {
      (void)detail::objects_in_payload(payload_bytes, where(), header.version);
    } catch (const Error& e) {
      return stop(e.what());
    }
    payload.resize(payload_bytes + 4);
    if (!read_exact(payload.data(), payload.size())) return stop(where() + ": truncated record");
    const auto body = std::span<const std::byte>(payload).first(payload_bytes);
    if (crc32(body) != load_u32(payload, payload_bytes))
      return stop(where() + ": record checksum mismatch (corrupt file)");
    try {
      detail::decode_payload(body, s, where(), header.version);
    } catch (const Error& e) {
      return stop(e.what());
    }
    offset += detail::kFramingBytes + payload_bytes;
    ++pushes_read;
    if (last_scene != s.info.scene) ++scenes_read;
    last_scene = s.info.scene;
    return true;
  }
};

Reader::Reader(const std::string& path) : Reader(path, OpenMode::finished_only) {}

Reader::Reader(const std::string& path, OpenMode mode) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->open(mode);
}

Reader::~Reader() = default;

const std::string& Reader::metadata_json() const { return impl_->metadata; }
std::uint32_t Reader::format_version() const { return impl_->header.version; }
bool ends_before_first_record(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot open dataset: " + ec.message());
  if (size < detail::kHeaderBytes) return true;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error(path + ": cannot open dataset: " + std::strerror(errno));
  std::array<std::byte, detail::kHeaderBytes> head{};
  const bool read = std::fread(head.data(), 1, head.size(), f) == head.size();
  std::fclose(f);
  if (!read) throw Error(path + ": cannot read its header");
  try {
    const detail::Header h = detail::decode_header(head, path);
    return size < detail::kHeaderBytes + h.metadata_bytes;
  } catch (const Error&) {
    return false;  // not a torn start: the Reader reports what it is
  }
}

std::uint64_t Reader::pushes() const { return impl_->header.pushes; }
std::uint64_t Reader::scenes() const { return impl_->header.scenes; }
bool Reader::finished() const { return impl_->header.finished; }
std::uint64_t Reader::offset() const { return impl_->offset; }

bool Reader::next(Sample& sample) { return impl_->next(sample); }

void Reader::rewind() {
  if (std::fseek(impl_->file, static_cast<long>(impl_->records_start), SEEK_SET) != 0)
    throw Error(impl_->path + ": seek failed");
  impl_->offset = impl_->records_start;
  impl_->pushes_read = impl_->scenes_read = 0;
  impl_->last_scene.reset();
  impl_->done = false;
}

}  // namespace pushgn::data
