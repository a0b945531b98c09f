// The loop tests of trainer_tests run the LibTorch backend.
#include "trainer/torch_backend.hpp"
#include "trainer/training_backends.hpp"

namespace pushgn::test {

std::vector<NamedBackend> training_backends() { return {{"torch", "checkpoint.pt", train::make_torch_backend}}; }

}  // namespace pushgn::test
