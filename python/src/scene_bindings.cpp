// pushgn.Scene and pushgn.load_scene: a scene as arrays of positions, rotations and sizes.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "pushgn/io.hpp"

namespace pushgn::python {

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "Boxes on the table: world frame, z up, table top at z = 0, metres.")
      .def(py::init([](const Array& positions, const Array& rotations, const Array& sizes,
                       const std::vector<std::string>& names) {
             return scene_from_arrays(positions, rotations, sizes, names);
           }),
           py::arg("positions"), py::arg("rotations"), py::arg("sizes"), py::arg("names") = std::vector<std::string>{},
           "A scene of N boxes: centres (N,3), world-from-object rotations (N,3,3), full edge lengths (N,3).")
      .def("__len__", [](const Scene& s) { return s.objects.size(); })
      .def_property_readonly("positions", &positions_of, "Box centres, (N,3) float64 (a copy).")
      .def_property_readonly("rotations", &rotations_of, "World-from-object rotations, (N,3,3) float64 (a copy).")
      .def_property_readonly("sizes", &sizes_of, "Full edge lengths, (N,3) float64 (a copy).")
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
