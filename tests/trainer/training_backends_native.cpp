// The loop tests of native_trainer_tests run the native backend.
#include "trainer/native/native_backend.hpp"
#include "trainer/training_backends.hpp"

namespace pushgn::test {

std::vector<NamedBackend> training_backends() { return {{"native", "checkpoint.pgnc", train::make_native_backend}}; }

}  // namespace pushgn::test
