// Thread pool (see thread_pool.hpp). Indices are handed out through one atomic ticket that
// carries the generation, so a worker waking late cannot take work of a newer run, and run()
// waits for the tasks, not for the workers.
#include "pushgn/kernels/thread_pool.hpp"

namespace pushgn::kernels {

ThreadPool::ThreadPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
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
    if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_.load(std::memory_order_relaxed)) {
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
  std::uint32_t generation;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = task;
    context_ = context;
    count_.store(count, std::memory_order_relaxed);
    use_ = use;
    generation = ++generation_;
    finished_.store(0, std::memory_order_relaxed);
    ticket_.store(static_cast<std::uint64_t>(generation) << 32, std::memory_order_release);
  }
  wake_.notify_all();
  drain(0, generation);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return finished_.load(std::memory_order_acquire) >= count; });
}

void ThreadPool::work(int thread) {
  std::uint32_t seen = 0;
  for (;;) {
    std::uint32_t generation;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation = generation_;
      if (thread >= use_) continue;
    }
    drain(thread, generation);
  }
}

}  // namespace pushgn::kernels
