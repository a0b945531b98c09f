// Fuzzes the native trainer's .pgnc reader. The file-size field and the checksum are set to match
// every input so mutations reach the structural checks behind them instead of all failing there.
#include <cstdint>
#include <vector>

#include "pushgn/checksum.hpp"
#include "trainer/native/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::byte> bytes(reinterpret_cast<const std::byte*>(data),
                               reinterpret_cast<const std::byte*>(data) + size);
  if (bytes.size() >= 64) {
    for (int i = 0; i < 8; ++i) bytes[8 + i] = static_cast<std::byte>(std::uint64_t(bytes.size()) >> (8 * i));
    for (int i = 0; i < 4; ++i) bytes[16 + i] = std::byte{0};
    const std::uint32_t crc = pushgn::crc32(bytes);
    for (int i = 0; i < 4; ++i) bytes[16 + i] = static_cast<std::byte>(crc >> (8 * i));
  }
  try {
    (void)pushgn::train::native::parse_checkpoint(bytes);
  } catch (const pushgn::Error&) {
  }
  return 0;
}
