// Thread pool (see thread_pool.hpp). Indices are handed out through one atomic ticket that
// carries the generation, so a worker waking late cannot take work of a newer run, and run()
// waits for the tasks, not for the workers.
#include "pushgn/kernels/thread_pool.hpp"

#include <chrono>

namespace pushgn::kernels {
namespace {

// One polling step: tells the core that this is a spin loop (frees the sibling hyper-thread).
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Polls ready() for up to kSpinMicroseconds; true as soon as it holds.
template <class Ready>
bool spin_until(Ready ready) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point end = Clock::now() + std::chrono::microseconds(ThreadPool::kSpinMicroseconds);
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
      relax();
    }
    if (Clock::now() >= end) return ready();
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadPool::drain(int thread, std::uint32_t generation) {
  for (;;) {
    std::uint64_t t = ticket_.load(std::memory_order_acquire);
    do {
      if (static_cast<std::uint32_t>(t >> 32) != generation ||
          static_cast<int>(t & 0xFFFFFFFFu) >= count_.load(std::memory_order_relaxed)) {
        return;
      }
    } while (!ticket_.compare_exchange_weak(t, t + 1, std::memory_order_acq_rel, std::memory_order_acquire));
    task_(context_, static_cast<int>(t & 0xFFFFFFFFu), thread);
    // seq_cst on both sides: either this thread sees the caller's caller_sleeps_ or the caller
    // sees this increment before it sleeps (a store-load pair needs the total order).
    if (finished_.fetch_add(1, std::memory_order_seq_cst) + 1 == count_.load(std::memory_order_relaxed) &&
        caller_sleeps_.load(std::memory_order_seq_cst)) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_all();
    }
  }
}

void ThreadPool::run(int count, int use, Task task, void* context) {
  if (count <= 0) return;
  if (workers_.empty() || count == 1 || use <= 1) {
    for (int i = 0; i < count; ++i) task(context, i, 0);
    return;
  }
  // The new ticket first: a worker still in drain() of the previous run holds a ticket of that
  // generation, and its compare-exchange must fail from here on, before count_ grows (with the
  // new count and the old ticket it could take an index of the new run twice).
  const std::uint32_t generation = generation_.load(std::memory_order_relaxed) + 1;
  ticket_.store(static_cast<std::uint64_t>(generation) << 32, std::memory_order_seq_cst);
  task_ = task;
  context_ = context;
  count_.store(count, std::memory_order_relaxed);
  use_.store(use, std::memory_order_relaxed);
  finished_.store(0, std::memory_order_relaxed);
  {
    // Under the mutex, so that a worker between its last check and its sleep cannot miss it.
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.store(generation, std::memory_order_release);
  }
  wake_.notify_all();
  drain(0, generation);
  auto all_done = [&] { return finished_.load(std::memory_order_seq_cst) >= count; };
  if (spin_until(all_done)) return;
  std::unique_lock<std::mutex> lock(mutex_);
  caller_sleeps_.store(true, std::memory_order_seq_cst);
  done_.wait(lock, all_done);
  caller_sleeps_.store(false, std::memory_order_relaxed);
}

bool ThreadPool::wait_for_run(std::uint32_t seen) {
  auto ready = [&] {
    return stop_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen;
  };
  if (!spin_until(ready)) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, ready);
  }
  return !stop_.load(std::memory_order_acquire);
}

void ThreadPool::work(int thread) {
  std::uint32_t seen = 0;
  while (wait_for_run(seen)) {
    seen = generation_.load(std::memory_order_acquire);
    if (thread < use_.load(std::memory_order_relaxed)) drain(thread, seen);
  }
}

}  // namespace pushgn::kernels
