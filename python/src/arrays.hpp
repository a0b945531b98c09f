// NumPy <-> pushgn value conversions for the Python module: shapes are checked here and named in
// the ValueError; values (NaN, rotations that are not proper orthonormal) are checked by the
// library, whose pushgn::Error becomes ValueError too.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "pushgn/io.hpp"
#include "pushgn/types.hpp"

namespace pushgn::python {

namespace py = pybind11;

// A C-contiguous float64 array, converted from any numeric array or sequence.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Throws ValueError unless `a` has exactly `shape` (-1: any length); returns it.
inline const Array& expect_shape(const Array& a, std::initializer_list<py::ssize_t> shape, const char* what) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t d = 0; ok && d < shape.size(); ++d) {
    const py::ssize_t want = shape.begin()[d];
    ok = want < 0 || a.shape(static_cast<py::ssize_t>(d)) == want;
  }
  if (!ok) {
    std::string want = "(", got = "(";
    for (py::ssize_t s : shape) want += (s < 0 ? std::string("n") : std::to_string(s)) + ", ";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) got += std::to_string(a.shape(d)) + ", ";
    want = want.substr(0, want.size() - 2) + ")";
    got = a.ndim() == 0 ? "()" : got.substr(0, got.size() - 2) + ")";
    throw py::value_error(std::string(what) + ": expected shape " + want + ", got " + got);
  }
  return a;
}

// A scene from arrays positions (N,3), rotations (N,3,3), sizes (N,3) and optional names.
inline Scene scene_from_arrays(const Array& positions, const Array& rotations, const Array& sizes,
                               const std::vector<std::string>& names) {
  expect_shape(positions, {-1, 3}, "positions");
  const py::ssize_t n = positions.shape(0);
  expect_shape(rotations, {n, 3, 3}, "rotations");
  expect_shape(sizes, {n, 3}, "sizes");
  if (!names.empty() && static_cast<py::ssize_t>(names.size()) != n) {
    throw py::value_error("names: " + std::to_string(names.size()) + " names for " + std::to_string(n) + " objects");
  }
  Scene s;
  s.objects.resize(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    Object& o = s.objects[static_cast<std::size_t>(i)];
    if (!names.empty()) o.name = names[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) o.position[k] = positions.at(i, k);
    for (int k = 0; k < 3; ++k) o.size[k] = sizes.at(i, k);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) o.rotation[3 * r + c] = rotations.at(i, r, c);
  }
  validate_names(s, [](std::size_t i) { return "names[" + std::to_string(i) + "]"; });  // as scene files are
  return s;
}

// Shapes ("box", "cylinder") and material (N values each, NaN: unknown) set on the objects of `s`;
// an empty list or an absent array leaves the defaults (boxes, unknown material).
inline void set_shapes_and_material(Scene& s, const std::vector<std::string>& shapes,
                                    const std::optional<Array>& friction, const std::optional<Array>& mass) {
  const py::ssize_t n = static_cast<py::ssize_t>(s.objects.size());
  if (!shapes.empty() && static_cast<py::ssize_t>(shapes.size()) != n)
    throw py::value_error("shapes: " + std::to_string(shapes.size()) + " shapes for " + std::to_string(n) + " objects");
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (shapes[i] == "box") {
      s.objects[i].shape = ShapeKind::box;
    } else if (shapes[i] == "cylinder") {
      s.objects[i].shape = ShapeKind::cylinder;
    } else {
      throw py::value_error("shapes[" + std::to_string(i) + "]: expected 'box' or 'cylinder', got '" + shapes[i] + "'");
    }
  }
  for (const auto& [values, field, what] :
       {std::tuple{&friction, &Object::friction, "friction"}, std::tuple{&mass, &Object::mass, "mass"}}) {
    if (!*values) continue;
    expect_shape(**values, {n}, what);
    for (py::ssize_t i = 0; i < n; ++i) {
      const double v = (*values)->at(i);
      if (!std::isnan(v)) s.objects[static_cast<std::size_t>(i)].*field = v;
    }
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) validate_object(s.objects[i], "object " + std::to_string(i));
}

// One optional value per object (friction or mass), NaN where unknown, as an (N,) array.
inline Array optional_values(const Scene& s, std::optional<double> Object::*field) {
  Array a({static_cast<py::ssize_t>(s.objects.size())});
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    v(static_cast<py::ssize_t>(i)) = (s.objects[i].*field).value_or(std::nan(""));
  return a;
}

// One Vec3 field of every object (position or size) as an (N,3) array.
inline Array vec3_rows(const Scene& s, Vec3 Object::*field) {
  Array a({static_cast<py::ssize_t>(s.objects.size()), py::ssize_t{3}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    for (int k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = (s.objects[i].*field)[k];
  return a;
}

// Box centres of a scene, (N,3).
inline Array positions_of(const Scene& s) { return vec3_rows(s, &Object::position); }
// Full edge lengths of a scene's boxes, (N,3).
inline Array sizes_of(const Scene& s) { return vec3_rows(s, &Object::size); }

// World-from-object rotations of a scene, (N,3,3).
inline Array rotations_of(const Scene& s) {
  Array a({static_cast<py::ssize_t>(s.objects.size()), py::ssize_t{3}, py::ssize_t{3}});
  auto v = a.mutable_unchecked<3>();
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v(static_cast<py::ssize_t>(i), r, c) = s.objects[i].rotation[3 * r + c];
  return a;
}

// Pushes from directions (B,3) and endpoints (B,3).
inline std::vector<Push> pushes_from_arrays(const Array& directions, const Array& endpoints) {
  expect_shape(directions, {-1, 3}, "directions");
  expect_shape(endpoints, {directions.shape(0), 3}, "endpoints");
  std::vector<Push> p(static_cast<std::size_t>(directions.shape(0)));
  for (py::ssize_t i = 0; i < directions.shape(0); ++i) {
    for (int k = 0; k < 3; ++k) {
      p[static_cast<std::size_t>(i)].direction[k] = directions.at(i, k);
      p[static_cast<std::size_t>(i)].endpoint[k] = endpoints.at(i, k);
    }
  }
  return p;
}

}  // namespace pushgn::python
