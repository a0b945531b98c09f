// Wavefront OBJ meshes for static obstacles: vertices and (fanned) faces, nothing else. Numbers
// are read with std::from_chars, so a program's locale (a decimal comma) does not change them.
#include <charconv>
#include <cmath>

#include "io/whole_file.hpp"
#include "pushgn/planning_scene.hpp"

namespace pushgn {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits off the next whitespace-separated token of `line` (empty at the end).
std::string_view next_token(std::string_view& line) {
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  std::size_t j = i;
  while (j < line.size() && !is_space(line[j])) ++j;
  const std::string_view token = line.substr(i, j - i);
  line.remove_prefix(j);
  return token;
}

// Where std::from_chars should start reading a number token: past a leading '+', which it does
// not take (a '+' before a '-' is left in place, so "+-1" stays an error).
const char* number_start(std::string_view token) {
  return token.data() + (token.size() > 1 && token[0] == '+' && token[1] != '-' ? 1 : 0);
}

// Resolves one face token "i", "i/t", "i//n" or "i/t/n" (1-based, negative = from the end).
int face_index(std::string_view token, std::size_t vertex_count, const std::string& where) {
  const std::string_view head = token.substr(0, token.find('/'));
  long long i = 0;
  const auto [end, ec] = std::from_chars(number_start(head), head.data() + head.size(), i);
  if (head.empty() || ec != std::errc() || end != head.data() + head.size())
    throw Error(where + ": bad face index '" + std::string(token) + "'");
  const long long n = static_cast<long long>(vertex_count);
  const long long resolved = i > 0 ? i - 1 : n + i;
  if (i == 0 || resolved < 0 || resolved >= n) {
    throw Error(where + ": face index " + std::string(head) + " out of range (" + std::to_string(n) +
                " vertices so far)");
  }
  return static_cast<int>(resolved);
}

}  // namespace

TriangleMesh parse_obj(std::string_view text, const std::string& source) {
  TriangleMesh mesh;
  long long number = 0;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    ++number;
    const std::string_view kind = next_token(line);
    if (kind.empty() || kind[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(number);
    if (kind == "v") {
      Vec3 v{};
      for (double& x : v) {
        const std::string_view token = next_token(line);
        if (token.empty()) throw Error(where + ": a vertex needs 3 coordinates");
        const auto [end, ec] = std::from_chars(number_start(token), token.data() + token.size(), x);
        if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(x))
          throw Error(where + ": bad vertex coordinate '" + std::string(token) + "'");
      }
      if (mesh.vertices.size() >= kMaxMeshVertices)
        throw Error(where + ": more than " + std::to_string(kMaxMeshVertices) + " vertices");
      mesh.vertices.push_back(v);
    } else if (kind == "f") {
      int first = -1, previous = -1, count = 0;
      for (std::string_view token = next_token(line); !token.empty(); token = next_token(line), ++count) {
        const int index = face_index(token, mesh.vertices.size(), where);
        if (count == 0) first = index;
        if (count >= 2) {  // fanned: (first, previous, this)
          if (mesh.triangles.size() >= kMaxMeshTriangles)
            throw Error(where + ": more than " + std::to_string(kMaxMeshTriangles) + " triangles");
          mesh.triangles.push_back({first, previous, index});
        }
        previous = index;
      }
      if (count < 3) throw Error(where + ": a face needs at least 3 vertices");
    }
    // Normals, texture coordinates, groups and materials do not matter for collisions.
  }
  if (mesh.triangles.empty()) throw Error(source + ": OBJ file has no faces");
  return mesh;
}

TriangleMesh load_obj(const std::string& path) {
  return parse_obj(detail::read_whole_file(path, "OBJ file", detail::kMaxMeshFileBytes), path);
}

}  // namespace pushgn
