// Whole-file reads with the checks every text reader needs (see text_file.hpp).
#include "io/text_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pushgn/types.hpp"

namespace pushgn::detail {

std::string read_text_file(const std::string& path, const char* what, std::size_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw Error(path + ": cannot open " + what);
  if (!std::filesystem::is_regular_file(status)) throw Error(path + ": not a regular file (" + what + " expected)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read " + what);
  if (size > max_bytes) {
    char sizes[96];
    std::snprintf(sizes, sizeof sizes, "%.1f MiB, more than the limit of %.0f MiB", double(size) / double(1u << 20),
                  double(max_bytes) / double(1u << 20));
    throw Error(path + ": " + what + " of " + sizes);
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open " + what);
  std::string text(static_cast<std::size_t>(size), '\0');
  f.read(text.data(), static_cast<std::streamsize>(size));
  if (f.gcount() != static_cast<std::streamsize>(size)) throw Error(path + ": cannot read " + what);
  return text;
}

}  // namespace pushgn::detail
