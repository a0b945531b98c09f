// Little-endian encoding with bounds checks, independent of the host's byte order: the one byte
// codec of pushgn's binary formats (.pgnw weights, .pgnd datasets, the native trainer's .pgnc
// checkpoints). Streams: ByteWriter / ByteReader; fixed offsets: append_* / load_*.
//
//   pushgn::ByteWriter w;  w.u32(7);  w.f64(0.5);
//   pushgn::ByteReader r(w.bytes(), "example");  std::uint32_t a = r.u32();  double b = r.f64();
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pushgn/types.hpp"

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")
namespace pushgn {

// Appends a little-endian field to `out`.
inline void append_u32(std::vector<std::byte>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>(v >> (8 * i)));
}
inline void append_u64(std::vector<std::byte>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>(v >> (8 * i)));
}
inline void append_f64(std::vector<std::byte>& out, double v) { append_u64(out, std::bit_cast<std::uint64_t>(v)); }

// Reads a little-endian field at offset `at`; the caller has checked that `in` is long enough.
inline std::uint32_t load_u32(std::span<const std::byte> in, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(in[at + i]) << (8 * i);
  return v;
}
inline std::uint64_t load_u64(std::span<const std::byte> in, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(in[at + i]) << (8 * i);
  return v;
}
inline double load_f64(std::span<const std::byte> in, std::size_t at) {
  return std::bit_cast<double>(load_u64(in, at));
}

// Appends little-endian fields to a growing buffer.
class ByteWriter {
 public:
  // Appends one field.
  void u32(std::uint32_t v) { append_u32(bytes_, v); }
  void u64(std::uint64_t v) { append_u64(bytes_, v); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  // Appends bytes as they are.
  void raw(std::span<const std::byte> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  // Appends zero bytes up to a total of `size` (nothing if the buffer is that long already).
  void pad_to(std::size_t size) { bytes_.resize(std::max(size, bytes_.size()), std::byte{0}); }
  // Everything written so far.
  std::vector<std::byte>& bytes() { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

// Reads from a span; every read past its end throws Error("<what>: truncated ...").
class ByteReader {
 public:
  // Reads `bytes` (not copied: they must outlive the reader); `what` names the source in errors.
  ByteReader(std::span<const std::byte> bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  // Reads the next field.
  std::uint32_t u32() { return static_cast<std::uint32_t>(take(4)); }
  std::uint64_t u64() { return take(8); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  // The next n bytes as they are.
  std::span<const std::byte> raw(std::size_t n) {
    if (remaining() < n) take_failed(n);
    const std::span<const std::byte> out = bytes_.subspan(pos_, n);
    pos_ += n;
    return out;
  }
  // Skips to absolute offset `at` (not before the current position).
  void skip_to(std::size_t at) {
    if (at < pos_) throw Error(what_ + ": field at offset " + std::to_string(at) + " overlaps the one before");
    raw(at - pos_);
  }
  // Offset of the next read, and the bytes left after it.
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::uint64_t take(int n) {
    if (remaining() < static_cast<std::size_t>(n)) take_failed(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  [[noreturn]] void take_failed(std::size_t n) const {
    throw Error(what_ + ": truncated (needs " + std::to_string(pos_ + n) + " bytes, has " +
                std::to_string(bytes_.size()) + ")");
  }
  std::span<const std::byte> bytes_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace pushgn
#pragma GCC visibility pop
