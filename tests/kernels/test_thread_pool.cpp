// The thread pool: every index of every run exactly once, whatever the pool's size, the number
// of threads used, the gaps between runs (spinning or sleeping workers) and the task count.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "pushgn/kernels/thread_pool.hpp"

namespace pushgn::kernels {
namespace {

struct Counts {
  std::vector<std::atomic<int>> hits;
  std::atomic<int> bad_thread{0};
  int threads = 1;
  explicit Counts(int n) : hits(static_cast<std::size_t>(n)) {}
};

void count_task(void* context, int index, int thread) {
  Counts& c = *static_cast<Counts*>(context);
  if (thread < 0 || thread >= c.threads) c.bad_thread.fetch_add(1);
  c.hits[static_cast<std::size_t>(index)].fetch_add(1, std::memory_order_relaxed);
}

TEST(ThreadPool, EveryIndexOnceOverManyRuns) {
  for (int threads : {1, 2, 3, 4}) {
    ThreadPool pool(threads);
    ASSERT_EQ(pool.threads(), threads);
    for (int run = 0; run < 3000; ++run) {
      const int count = 1 + run % 37;
      const int use = 1 + run % threads;
      Counts c(count);
      c.threads = use;
      pool.run(count, use, count_task, &c);
      for (int i = 0; i < count; ++i) ASSERT_EQ(c.hits[static_cast<std::size_t>(i)].load(), 1) << "run " << run;
      ASSERT_EQ(c.bad_thread.load(), 0);
    }
  }
}

TEST(ThreadPool, RunsAfterWorkersFellAsleep) {
  ThreadPool pool(2);
  for (int run = 0; run < 4; ++run) {
    // Longer than the spin: the workers sleep on the condition variable and must be woken.
    std::this_thread::sleep_for(std::chrono::microseconds(3 * ThreadPool::kSpinMicroseconds));
    Counts c(64);
    c.threads = 2;
    pool.run(64, 2, count_task, &c);
    for (auto& h : c.hits) ASSERT_EQ(h.load(), 1);
  }
}

TEST(ThreadPool, CallerSleepsUntilASlowTaskEnds) {
  ThreadPool pool(2);
  std::atomic<int> done{0};
  struct Slow {
    std::atomic<int>* done;
  } slow{&done};
  // Two tasks that outlast the caller's spin: run() must still wait for both.
  pool.run(
      2, 2,
      [](void* context, int, int) {
        std::this_thread::sleep_for(std::chrono::microseconds(5 * ThreadPool::kSpinMicroseconds));
        static_cast<Slow*>(context)->done->fetch_add(1);
      },
      &slow);
  EXPECT_EQ(done.load(), 2);
}

}  // namespace
}  // namespace pushgn::kernels
