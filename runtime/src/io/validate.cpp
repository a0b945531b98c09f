// Semantic checks on objects and pushes, shared by the JSON readers and the API.
#include <cmath>
#include <cstdio>
#include <span>
#include <string_view>
#include <unordered_map>

#include "pushgn/geometry.hpp"
#include "pushgn/io.hpp"

namespace pushgn {
namespace {

constexpr double kOrthonormalTolerance = 1e-3;
constexpr double kHorizontalTolerance = 1e-6;

bool finite(std::span<const double> v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

std::string fixed(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

bool rotation_ok(const Mat3& r) {
  return finite(r) && orthonormality_error(r) <= kOrthonormalTolerance && determinant(r) >= 0;
}

bool size_ok(const Vec3& size) {
  for (double s : size) {
    if (!(s > 0) || !std::isfinite(s)) return false;
  }
  return true;
}

bool shape_ok(const Object& o) {
  switch (o.shape) {
    case ShapeKind::box:
      return true;
    case ShapeKind::cylinder:
      return o.size[0] == o.size[1];  // one diameter, stored twice
  }
  return false;
}

bool material_ok(const Object& o) {
  return (!o.friction || (*o.friction > 0 && *o.friction <= kMaxFriction)) &&
         (!o.mass || (*o.mass > 0 && *o.mass <= kMaxMass));
}

}  // namespace

std::string object_label(const Scene& scene, std::size_t index) {
  const std::string& name = scene.objects.at(index).name;
  return name.empty() ? "#" + std::to_string(index) : name;
}

bool is_valid_object(const Object& o) {
  return finite(o.position) && rotation_ok(o.rotation) && size_ok(o.size) && shape_ok(o) && material_ok(o);
}

void validate_rotation(const Mat3& r, const std::string& where) {
  if (!finite(r)) throw Error(where + ": not finite");
  const double err = orthonormality_error(r);
  if (err > kOrthonormalTolerance)
    throw Error(where + ": not orthonormal (max |R^T R - I| = " + fixed(err) + " > 1e-3)");
  if (determinant(r) < 0) throw Error(where + ": a reflection (determinant -1), not a rotation");
}

void validate_size(const Vec3& size, const std::string& where) {
  if (!finite(size)) throw Error(where + ": not finite");
  for (double s : size) {
    if (!(s > 0)) throw Error(where + ": must be positive (got " + fixed(s) + ")");
  }
}

void validate_names(const Scene& scene, const std::function<std::string(std::size_t)>& where_name) {
  std::unordered_map<std::string_view, std::size_t> first;  // name -> the first object of that name
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string& name = scene.objects[i].name;
    if (name.empty()) continue;
    const auto [it, inserted] = first.emplace(name, i);
    if (!inserted) {
      throw Error(where_name(i) + ": \"" + name + "\" is also the name of object " + std::to_string(it->second));
    }
  }
}

void validate_object(const Object& o, const std::string& where) {
  if (is_valid_object(o)) return;  // the common case builds no message strings
  if (!finite(o.position)) throw Error(where + " position: not finite");
  validate_rotation(o.rotation, where + " rotation");
  validate_size(o.size, where + " size");
  if (!shape_ok(o)) {
    if (o.shape == ShapeKind::cylinder)
      throw Error(where + " size: a cylinder's first two sizes are its diameter and must be equal");
    throw Error(where + ": unknown shape " + std::to_string(static_cast<unsigned>(o.shape)));
  }
  if (o.friction && !(*o.friction > 0 && *o.friction <= kMaxFriction))
    throw Error(where + " friction: must be in (0, 5], got " + fixed(*o.friction));
  throw Error(where + " mass: must be in (0, 10000] kg, got " + fixed(o.mass.value_or(0)));
}

Push validated_push(const Push& push, const std::string& where) {
  if (!finite(push.direction)) throw Error(where + ": direction is not finite");
  if (!finite(push.endpoint)) throw Error(where + ": endpoint is not finite");
  const double n = std::hypot(push.direction[0], push.direction[1], push.direction[2]);
  if (!(n > 1e-12)) throw Error(where + ": direction is zero");
  if (std::abs(push.direction[2]) > kHorizontalTolerance * n) {
    throw Error(where + ": direction must be horizontal (d_z = " + fixed(push.direction[2]) + ")");
  }
  Push p = push;
  p.direction = {push.direction[0] / n, push.direction[1] / n, 0.0};
  return p;
}

}  // namespace pushgn
