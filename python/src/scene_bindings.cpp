// pushgn.Scene and pushgn.load_scene: a scene as arrays of positions, rotations and sizes.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "pushgn/io.hpp"

namespace pushgn::python {

namespace {

// One Vec3 field of every object (position or size) as an (N,3) array.
Array vec3_rows(const Scene& s, Vec3 Object::*field) {
  Array a({static_cast<py::ssize_t>(s.objects.size()), py::ssize_t{3}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    for (int k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = (s.objects[i].*field)[k];
  return a;
}

Array rotations_of(const Scene& s) {
  Array a({static_cast<py::ssize_t>(s.objects.size()), py::ssize_t{3}, py::ssize_t{3}});
  auto v = a.mutable_unchecked<3>();
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v(static_cast<py::ssize_t>(i), r, c) = s.objects[i].rotation[3 * r + c];
  return a;
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "Boxes on the table: world frame, z up, table top at z = 0, metres.")
      .def(py::init([](const Array& positions, const Array& rotations, const Array& sizes,
                       const std::vector<std::string>& names) {
             return scene_from_arrays(positions, rotations, sizes, names);
           }),
           py::arg("positions"), py::arg("rotations"), py::arg("sizes"), py::arg("names") = std::vector<std::string>{},
           "A scene of N boxes: centres (N,3), world-from-object rotations (N,3,3), full edge lengths (N,3).")
      .def("__len__", [](const Scene& s) { return s.objects.size(); })
      .def_property_readonly(
          "positions", [](const Scene& s) { return vec3_rows(s, &Object::position); },
          "Box centres, (N,3) float64 (a copy).")
      .def_property_readonly("rotations", &rotations_of, "World-from-object rotations, (N,3,3) float64 (a copy).")
      .def_property_readonly(
          "sizes", [](const Scene& s) { return vec3_rows(s, &Object::size); },
          "Full edge lengths, (N,3) float64 (a copy).")
      .def_property_readonly(
          "names",
          [](const Scene& s) {
            std::vector<std::string> n;
            for (const Object& o : s.objects) n.push_back(o.name);
            return n;
          },
          "Object names ('' where unnamed).")
      .def("to_json", &scene_to_json, "The scene as a scene document (docs/json-formats.md).")
      .def("__repr__",
           [](const Scene& s) { return "<pushgn.Scene of " + std::to_string(s.objects.size()) + " boxes>"; });
  m.def("load_scene", &load_scene, py::arg("path"), "Loads a scene document (docs/json-formats.md).");
}

}  // namespace pushgn::python
