// Planning-scene files: a scene file plus optional "frame", "reachable" and "obstacles".
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/json_fields.hpp"
#include "io/json_locator.hpp"
#include "io/whole_file.hpp"
#include "pushgn/io.hpp"
#include "pushgn/planning_scene.hpp"

namespace pushgn {

using nlohmann::json;

namespace {

Point2 read_point2(const json& j, const std::string& path, const detail::Where& where) {
  if (!j.is_array() || j.size() != 2) throw Error(where(path) + ": expected an array of 2 numbers");
  Point2 p{};
  for (std::size_t i = 0; i < 2; ++i) {
    if (!j[i].is_number()) throw Error(where(detail::child(path, i)) + ": expected a number");
    p[i] = j[i].get<double>();
    if (!std::isfinite(p[i])) throw Error(where(detail::child(path, i)) + ": number is not finite");
  }
  return p;
}

std::string join_path(const std::string& dir, const std::string& file) {
  if (file.empty() || file[0] == '/' || dir.empty()) return file;
  return dir + "/" + file;
}

}  // namespace

PlanningScene parse_planning_scene(std::string_view text, const std::string& source, const std::string& base_dir) {
  PlanningScene ps;
  ps.scene = parse_scene(text, source);  // the objects, validated exactly as any scene file
  const detail::JsonLocator locator(text, source);
  const detail::Where where = [&](const std::string& path) { return locator.where(path); };
  const json doc = json::parse(text);

  if (doc.contains("frame")) {
    const json& f = doc["frame"];
    ps.frame.right = detail::read_numbers<3>(detail::member(f, "frame", "right", where), "frame.right", where);
    ps.frame.forward = detail::read_numbers<3>(detail::member(f, "frame", "forward", where), "frame.forward", where);
    ps.frame = validated_frame(ps.frame, where("frame"));
  }
  if (doc.contains("reachable")) {
    const json& r = doc["reachable"];
    ReachRegion region;
    region.min = read_point2(detail::member(r, "reachable", "min", where), "reachable.min", where);
    region.max = read_point2(detail::member(r, "reachable", "max", where), "reachable.max", where);
    if (region.min[0] >= region.max[0] || region.min[1] >= region.max[1]) {
      throw Error(where("reachable") + ": min must be below max in x and y");
    }
    ps.reachable = region;
  }
  if (doc.contains("obstacles")) {
    const json& list = doc["obstacles"];
    if (!list.is_array()) throw Error(where("obstacles") + ": expected an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = detail::child("obstacles", i);
      const json& o = list[i];
      if (o.is_object() && o.contains("box")) {
        ps.obstacles.boxes.push_back(detail::read_object(o["box"], detail::child(path, "box"), where));
      } else if (o.is_object() && o.contains("mesh")) {
        if (!o["mesh"].is_string()) throw Error(where(detail::child(path, "mesh")) + ": expected an OBJ file name");
        try {
          ps.obstacles.meshes.push_back(load_obj(join_path(base_dir, o["mesh"].get<std::string>())));
        } catch (const Error& e) {
          throw Error(where(detail::child(path, "mesh")) + ": " + e.what());
        }
      } else {
        throw Error(where(path) + ": expected {\"box\":{...}} or {\"mesh\":\"file.obj\"}");
      }
    }
  }
  return ps;
}

PlanningScene load_planning_scene(const std::string& path) {
  const std::string text = detail::read_whole_file(path, "scene file", detail::kMaxSceneFileBytes);
  const std::size_t slash = path.find_last_of('/');
  return parse_planning_scene(text, path, slash == std::string::npos ? "." : path.substr(0, slash));
}

}  // namespace pushgn
