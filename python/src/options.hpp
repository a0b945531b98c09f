// Predictor options from the Python keyword arguments (threads, isa, precision, max_objects).
#pragma once

#include <string>

#include "arrays.hpp"
#include "pushgn/model.hpp"

namespace pushgn::python {

// An ISA as isa_name() writes it; ValueError listing the names otherwise.
inline Isa parse_isa(const std::string& name) {
  for (Isa isa : {Isa::automatic, Isa::scalar, Isa::avx2, Isa::avx512, Isa::avx512bf16}) {
    if (name == isa_name(isa)) return isa;
  }
  throw py::value_error("isa: unknown '" + name + "' (automatic, scalar, avx2, avx512 or avx512bf16)");
}

// "fp32" or "bf16"; ValueError otherwise.
inline Precision parse_precision(const std::string& name) {
  if (name == "fp32") return Precision::fp32;
  if (name == "bf16") return Precision::bf16;
  if (name == "int8") return Precision::int8;
  throw py::value_error("precision: unknown '" + name + "' (fp32, bf16 or int8)");
}

// The options of a Predictor made from Python (the library checks the ranges).
inline PredictorOptions predictor_options(int threads, const std::string& isa, const std::string& precision,
                                          int max_objects) {
  PredictorOptions o;
  o.threads = threads;
  o.isa = parse_isa(isa);
  o.precision = parse_precision(precision);
  o.max_objects = max_objects;
  return o;
}

}  // namespace pushgn::python
