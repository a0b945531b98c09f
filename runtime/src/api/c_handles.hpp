// The C API's model handle, shared by the prediction and planner API files (a planner can be
// created from a loaded model).
#pragma once

#include "pushgn/model.hpp"
#include "pushgn/pushgn.h"

struct pushgn_model {
  pushgn::Model model;  // immutable and shared (a Model copy shares its parameters)
};
