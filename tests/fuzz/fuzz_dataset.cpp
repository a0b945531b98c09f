// Fuzzes the .pgnd dataset reader (docs/dataset-format.md). The checksums are set to match every
// input (metadata, header, and each record the lengths delimit), so mutations reach the checks
// behind them instead of all failing there. Any input must read or throw pushgn::Error, in both
// open modes, and a rewind must read the same records again.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "dataset/dataset.hpp"
#include "pushgn/checksum.hpp"

namespace {

std::uint32_t u32(const std::vector<std::byte>& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

std::uint32_t crc_of(const std::vector<std::byte>& b, std::size_t at, std::size_t n) {
  return pushgn::crc32(std::span(b.data() + at, n));
}

void fix_checksums(std::vector<std::byte>& b) {
  if (b.size() < 64) return;
  const std::size_t m = u32(b, 20);
  if (64 + m <= b.size()) put_u32(b, 48, crc_of(b, 64, m));
  put_u32(b, 60, crc_of(b, 0, 60));
  for (std::size_t at = 64 + m; at + 4 <= b.size() && at >= 64;) {
    const std::size_t l = u32(b, at);
    if (l > b.size() || at + 8 + l > b.size()) break;
    put_u32(b, at + 4 + l, crc_of(b, at + 4, l));
    at += 8 + l;
  }
}

// Reads every record; returns how many.
long long read_all(pushgn::data::Reader& r) {
  pushgn::data::Sample s;
  long long n = 0;
  while (r.next(s)) ++n;
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::byte> bytes(reinterpret_cast<const std::byte*>(data),
                               reinterpret_cast<const std::byte*>(data) + size);
  fix_checksums(bytes);
  // An in-memory file the reader opens by path, as it would any other.
  static const int fd = memfd_create("pushgn-fuzz.pgnd", 0);
  if (fd < 0) std::abort();
  if (ftruncate(fd, 0) != 0 || pwrite(fd, bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size()))
    std::abort();
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  for (const auto mode : {pushgn::data::OpenMode::finished_only, pushgn::data::OpenMode::allow_unfinished}) {
    try {
      pushgn::data::Reader r(path, mode);
      (void)r.metadata_json();
      const long long first = read_all(r);
      r.rewind();
      if (read_all(r) != first) std::abort();  // the same file read twice must give the same records
    } catch (const pushgn::Error&) {
    }
  }
  return 0;
}
