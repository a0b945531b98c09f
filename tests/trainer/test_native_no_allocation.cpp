// A warm native training step allocates nothing: a counting global operator new (this test
// binary only) around repeated steps — forward, backward and Adam — on batches already seen.
#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "trainer/native/adam.hpp"
#include "trainer/native/kernel_dense.hpp"
#include "trainer/native/network.hpp"
#include "trainer/native_test_support.hpp"
#include "trainer/trainer.hpp"

namespace pushgn::train::native {
namespace {

TEST(NativeNoAllocation, WarmTrainingStepsAllocateNothing) {
  Normalisation norm;
  // Large enough that the element-wise passes and products run on both threads of the pool.
  std::vector<int> objects;
  for (int i = 0; i < 64; ++i) objects.push_back(1 + i % 10);
  const PushBatch a = test::native_batch(objects, 3, &norm);
  const PushBatch b = test::native_batch({2, 5, 1, 3}, 4);
  Network<float> net(canonical_paper(), norm, std::make_unique<KernelDense>(2));
  Adam<float> adam(net.parameters().size());
  for (const PushBatch* batch : {&a, &b}) {  // sizes every buffer
    net.train_step(*batch);
    adam.step(net.parameters(), net.gradients(), 1e-3, 1.0);
  }
  EXPECT_EQ(test::count_allocations([&] {
              for (const PushBatch* batch : {&b, &a, &b}) {
                net.train_step(*batch);
                adam.step(net.parameters(), net.gradients(), 1e-3, 1.0);
              }
            }),
            0);
}

}  // namespace
}  // namespace pushgn::train::native
