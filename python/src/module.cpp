// The pushgn Python module (docs/python.md): the C++ library with NumPy arrays in and out, the
// GIL released while the library predicts or plans. No logic of its own beyond conversions.
#include <pybind11/pybind11.h>

#include "pushgn/types.hpp"
#include "pushgn/version.hpp"

namespace pushgn::python {
void bind_scene(pybind11::module_& m);
void bind_predictor(pybind11::module_& m);
void bind_planner(pybind11::module_& m);
void bind_eval(pybind11::module_& m);
}  // namespace pushgn::python

PYBIND11_MODULE(_pushgn, m) {
  m.doc() = "Predict how pushes move boxes on a table, and plan pushes that reach spatial-relation goals.";
  m.attr("__version__") = pushgn::kVersion;
  // Every library error (bad input, unreadable or corrupt files) is a ValueError with its message.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pushgn::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  pushgn::python::bind_scene(m);
  pushgn::python::bind_predictor(m);
  pushgn::python::bind_planner(m);
  pushgn::python::bind_eval(m);
}
