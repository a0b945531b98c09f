// Wavefront OBJ meshes for static obstacles: vertices and (fanned) faces, nothing else.
#include <cmath>
#include <fstream>
#include <sstream>

#include "pushgn/planner.hpp"

namespace pushgn {
namespace {

// Resolves one face token "i", "i/t", "i//n" or "i/t/n" (1-based, negative = from the end).
int face_index(const std::string& token, std::size_t vertex_count, const std::string& where) {
  const std::string head = token.substr(0, token.find('/'));
  std::size_t used = 0;
  long long i = 0;
  try {
    i = std::stoll(head, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (head.empty() || used != head.size()) throw Error(where + ": bad face index '" + token + "'");
  const long long n = static_cast<long long>(vertex_count);
  const long long resolved = i > 0 ? i - 1 : n + i;
  if (i == 0 || resolved < 0 || resolved >= n) {
    throw Error(where + ": face index " + head + " out of range (" + std::to_string(n) + " vertices so far)");
  }
  return static_cast<int>(resolved);
}

}  // namespace

TriangleMesh load_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open OBJ file");
  TriangleMesh mesh;
  std::string line;
  for (long long number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number);
    std::istringstream fields(line);
    std::string kind;
    if (!(fields >> kind) || kind[0] == '#') continue;
    if (kind == "v") {
      Vec3 v{};
      for (double& x : v) {
        std::string token;
        if (!(fields >> token)) throw Error(where + ": a vertex needs 3 coordinates");
        std::size_t used = 0;
        try {
          x = std::stod(token, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != token.size() || !std::isfinite(x)) throw Error(where + ": bad vertex coordinate '" + token + "'");
      }
      mesh.vertices.push_back(v);
    } else if (kind == "f") {
      std::vector<int> face;
      for (std::string token; fields >> token;) face.push_back(face_index(token, mesh.vertices.size(), where));
      if (face.size() < 3) throw Error(where + ": a face needs at least 3 vertices");
      for (std::size_t k = 1; k + 1 < face.size(); ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
    }
    // Normals, texture coordinates, groups and materials do not matter for collisions.
  }
  if (mesh.triangles.empty()) throw Error(path + ": OBJ file has no faces");
  return mesh;
}

}  // namespace pushgn
