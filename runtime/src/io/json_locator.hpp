// Maps JSON paths such as "objects[1].rotation" to the line they start on, so errors found
// after parsing can still name a line. nlohmann's DOM keeps no positions; a SAX pass over the
// same text does.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace pushgn::detail {

class JsonLocator {
 public:
  // Parses `text` for positions; throws Error("<source>:<line>: <reason>") on a syntax error.
  JsonLocator(std::string_view text, std::string source);
  // "<source>:<line>: <path>" for a path seen while parsing (the nearest parent otherwise).
  std::string where(const std::string& path) const;

 private:
  std::string source_;
  std::map<std::string, long long> lines_;
};

// Appends a member or index to a path: child("objects", 1) == "objects[1]".
inline std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
inline std::string child(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

}  // namespace pushgn::detail
