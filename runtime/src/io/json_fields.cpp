// Field readers shared by scene files and push records.
#include "io/json_fields.hpp"

#include <cmath>
#include <cstdio>

#include "io/json_locator.hpp"
#include "pushgn/io.hpp"
#include "pushgn/shape.hpp"

namespace pushgn::detail {

using nlohmann::json;

const json& member(const json& j, const std::string& path, const std::string& key, const Where& where) {
  if (!j.is_object()) throw Error(where(path) + ": expected a JSON object");
  const auto it = j.find(key);
  if (it == j.end()) throw Error(where(path) + ": missing field \"" + key + "\"");
  return *it;
}

template <std::size_t N>
std::array<double, N> read_numbers(const json& j, const std::string& path, const Where& where) {
  if (!j.is_array() || j.size() != N) {
    throw Error(where(path) + ": expected an array of " + std::to_string(N) + " numbers" +
                (j.is_array() ? ", got " + std::to_string(j.size()) : ""));
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!j[i].is_number()) throw Error(where(child(path, i)) + ": expected a number");
    out[i] = j[i].get<double>();
    if (!std::isfinite(out[i])) throw Error(where(child(path, i)) + ": number is not finite");
  }
  return out;
}

template std::array<double, 3> read_numbers<3>(const json&, const std::string&, const Where&);
template std::array<double, 9> read_numbers<9>(const json&, const std::string&, const Where&);

namespace {

// A finite number at j[key], in (0, hi]; `what` is its unit for the message.
double positive_number(const json& j, const std::string& path, const char* key, double hi, const char* unit,
                       const Where& where) {
  const json& v = j[key];
  if (!v.is_number()) throw Error(where(child(path, key)) + ": expected a number (" + unit + ")");
  const double x = v.get<double>();
  if (!(x > 0 && x <= hi)) {  // NaN fails too
    char buf[96];
    std::snprintf(buf, sizeof buf, ": must be in (0, %g] %s, got %g", hi, unit, x);
    throw Error(where(child(path, key)) + buf);
  }
  return x;
}

}  // namespace

Object read_object(const json& j, const std::string& path, const Where& where) {
  Object o;
  if (!j.is_object()) throw Error(where(path) + ": expected a JSON object");
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw Error(where(child(path, "name")) + ": expected a string");
    o.name = j["name"].get<std::string>();
  }
  if (j.contains("shape")) {
    const json& shape = j["shape"];
    const std::string name = shape.is_string() ? shape.get<std::string>() : std::string();
    if (name == "box") {
      o.shape = ShapeKind::box;
    } else if (name == "cylinder") {
      o.shape = ShapeKind::cylinder;
    } else {
      throw Error(where(child(path, "shape")) + ": expected \"box\" or \"cylinder\"" +
                  (shape.is_string() ? ", got \"" + name + "\"" : ""));
    }
  }
  o.position = read_numbers<3>(member(j, path, "position", where), child(path, "position"), where);
  o.rotation = read_numbers<9>(member(j, path, "rotation", where), child(path, "rotation"), where);
  validate_rotation(o.rotation, where(child(path, "rotation")));
  switch (o.shape) {
    case ShapeKind::box:
      for (const char* key : {"radius", "height"})
        if (j.contains(key)) throw Error(where(child(path, key)) + ": a box has no " + key + " (a cylinder's field)");
      o.size = read_numbers<3>(member(j, path, "size", where), child(path, "size"), where);
      validate_size(o.size, where(child(path, "size")));
      break;
    case ShapeKind::cylinder: {
      if (j.contains("size")) throw Error(where(child(path, "size")) + ": a cylinder has radius and height, not size");
      member(j, path, "radius", where);
      member(j, path, "height", where);
      const double r = positive_number(j, path, "radius", 100, "m", where);
      const double h = positive_number(j, path, "height", 100, "m", where);
      o.size = {2 * r, 2 * r, h};
      break;
    }
  }
  if (j.contains("friction")) o.friction = positive_number(j, path, "friction", kMaxFriction, "(coefficient)", where);
  if (j.contains("mass") && j.contains("density"))
    throw Error(where(child(path, "density")) + ": give mass or density, not both");
  if (j.contains("mass")) o.mass = positive_number(j, path, "mass", kMaxMass, "kg", where);
  if (j.contains("density")) {
    o.mass = positive_number(j, path, "density", 1e5, "kg/m^3", where) * volume(o);
    if (!(*o.mass <= kMaxMass)) throw Error(where(child(path, "density")) + ": the mass it gives exceeds 10000 kg");
  }
  return o;
}

json object_to_json(const Object& o, bool with_name) {
  json j;
  if (with_name && !o.name.empty()) j["name"] = o.name;
  if (o.shape != ShapeKind::box) j["shape"] = shape_name(o.shape);
  j["position"] = o.position;
  j["rotation"] = o.rotation;
  switch (o.shape) {
    case ShapeKind::box:
      j["size"] = o.size;
      break;
    case ShapeKind::cylinder:
      j["radius"] = 0.5 * o.size[0];
      j["height"] = o.size[2];
      break;
  }
  if (o.friction) j["friction"] = *o.friction;
  if (o.mass) j["mass"] = *o.mass;
  return j;
}

}  // namespace pushgn::detail
