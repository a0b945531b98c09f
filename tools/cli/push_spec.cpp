#include "push_spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "args.hpp"

namespace pushgn::cli {
namespace {

Vec3 parse_triple(const std::string& text, const std::string& what) {
  Vec3 v{};
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    errno = 0;
    v[i] = std::strtod(p, &end);
    if (end == p || errno != 0 || !std::isfinite(v[i]))
      throw UsageError{"--push: " + what + " needs three numbers, got '" + text + "'"};
    p = end;
    if (i < 2) {
      if (*p != ',') throw UsageError{"--push: " + what + " needs three comma-separated numbers, got '" + text + "'"};
      ++p;
    }
  }
  if (*p != '\0') throw UsageError{"--push: trailing text in " + what + " '" + text + "'"};
  return v;
}

}  // namespace

Push parse_push_spec(const std::string& text) {
  const std::size_t semi = text.find(';');
  if (semi == std::string::npos) throw UsageError{"--push expects \"dx,dy,dz;ex,ey,ez\", got '" + text + "'"};
  return {parse_triple(text.substr(0, semi), "direction"), parse_triple(text.substr(semi + 1), "endpoint")};
}

}  // namespace pushgn::cli
