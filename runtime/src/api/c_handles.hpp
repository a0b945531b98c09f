// The C API's model handle, shared by the prediction and planner API files (a planner can be
// created from a loaded model).
#pragma once

#include "pushgn/model.hpp"
#include "pushgn/pushgn.h"

// The C++ definition of a C handle: its public header declares the type, but its members are the
// library's own and stay out of the exported names (docs/architecture.md, "Exports").
#define PUSHGN_HANDLE __attribute__((visibility("hidden")))

struct PUSHGN_HANDLE pushgn_model {
  pushgn::Model model;  // immutable and shared (a Model copy shares its parameters)
};
