// pushgn.Scene and pushgn.load_scene: a scene as arrays of positions, rotations and sizes.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "pushgn/io.hpp"

namespace pushgn::python {

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "Boxes and cylinders on the table: world frame, z up, table top at z = 0, metres.")
      .def(py::init([](const Array& positions, const Array& rotations, const Array& sizes,
                       const std::vector<std::string>& names, const std::vector<std::string>& shapes,
                       const std::optional<Array>& friction, const std::optional<Array>& mass) {
             Scene s = scene_from_arrays(positions, rotations, sizes, names);
             set_shapes_and_material(s, shapes, friction, mass);
             return s;
           }),
           py::arg("positions"), py::arg("rotations"), py::arg("sizes"), py::arg("names") = std::vector<std::string>{},
           py::arg("shapes") = std::vector<std::string>{}, py::arg("friction") = py::none(),
           py::arg("mass") = py::none(),
           "A scene of N objects: centres (N,3), world-from-object rotations (N,3,3), sizes (N,3): a box's full "
           "edge lengths, a cylinder's (2r, 2r, h) with its axis the object's z. shapes: 'box' (default) or "
           "'cylinder' per object; friction, mass (kg): (N,) each, NaN where unknown (docs/model.md, \"Material "
           "inputs\").")
      .def("__len__", [](const Scene& s) { return s.objects.size(); })
      .def_property_readonly("positions", &positions_of, "Box centres, (N,3) float64 (a copy).")
      .def_property_readonly("rotations", &rotations_of, "World-from-object rotations, (N,3,3) float64 (a copy).")
      .def_property_readonly("sizes", &sizes_of, "Sizes in each object's frame, (N,3) float64 (a copy).")
      .def_property_readonly(
          "shapes",
          [](const Scene& s) {
            std::vector<std::string> n;
            for (const Object& o : s.objects) n.push_back(shape_name(o.shape));
            return n;
          },
          "'box' or 'cylinder' per object.")
      .def_property_readonly(
          "friction", [](const Scene& s) { return optional_values(s, &Object::friction); },
          "Sliding friction per object, (N,) float64, NaN where unknown.")
      .def_property_readonly(
          "mass", [](const Scene& s) { return optional_values(s, &Object::mass); },
          "Mass per object (kg), (N,) float64, NaN where unknown.")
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
           [](const Scene& s) { return "<pushgn.Scene of " + std::to_string(s.objects.size()) + " objects>"; });
  m.def("load_scene", &load_scene, py::arg("path"), "Loads a scene document (docs/json-formats.md).");
}

}  // namespace pushgn::python
