// Fuzzes the scene-file and push-record parsers: any input must parse or throw pushgn::Error.
#include <cstdint>
#include <string_view>

#include "pushgn/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)pushgn::parse_scene(text, "fuzz");
  } catch (const pushgn::Error&) {
  }
  try {
    (void)pushgn::parse_push_record(text, "fuzz", 1);
  } catch (const pushgn::Error&) {
  }
  return 0;
}
