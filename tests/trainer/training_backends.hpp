// The training backends a test binary runs the loop tests with: native_trainer_tests (no Torch)
// gets the native backend, trainer_tests the LibTorch one (training_backends_*.cpp).
#pragma once

#include <string>
#include <vector>

#include "trainer/training_backend.hpp"

namespace pushgn::test {

struct NamedBackend {
  std::string name;        // test-name suffix
  std::string checkpoint;  // its checkpoint file name
  train::BackendFactory factory;
};

std::vector<NamedBackend> training_backends();

}  // namespace pushgn::test
