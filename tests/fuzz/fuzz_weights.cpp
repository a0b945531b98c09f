// Fuzzes the .pgnw loader. The checksum is recomputed on every input so mutations reach the
// structural checks behind it instead of all failing at the CRC.
#include <cstdint>
#include <vector>

#include "pushgn/checksum.hpp"
#include "pushgn/model.hpp"
#include "weights/pgnw_layout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::byte> bytes(reinterpret_cast<const std::byte*>(data),
                               reinterpret_cast<const std::byte*>(data) + size);
  if (bytes.size() >= pushgn::pgnw::kHeaderSize) {
    for (int i = 0; i < 4; ++i) bytes[pushgn::pgnw::kOffCrc + i] = std::byte{0};
    const std::uint32_t crc = pushgn::crc32(bytes);
    for (int i = 0; i < 4; ++i) bytes[pushgn::pgnw::kOffCrc + i] = static_cast<std::byte>(crc >> (8 * i));
  }
  try {
    const pushgn::Model model(pushgn::parse_weights(bytes));
    (void)model;
  } catch (const pushgn::Error&) {
  }
  return 0;
}
