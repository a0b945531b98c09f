// A fixed set of worker threads that run indexed tasks; the calling thread works too. The
// runtime's executor and the native trainer run their kernels on one.
//
// Waiting is spin-then-sleep: a worker that finished a run, and a caller waiting for the last
// task, poll for a bounded time (kSpinMicroseconds) before sleeping on a condition variable. A
// training step issues about a thousand short runs; waking a sleeping thread through the kernel
// costs tens of microseconds on a virtual machine, which made two threads no faster than one.
// The bound keeps an idle pool from holding a core: a loaded 2-core machine stays usable.
// Which thread runs which index is not fixed, so tasks must not depend on it for their results.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace pushgn::kernels {

class ThreadPool {
 public:
  // task(context, index, thread): thread is 0 for the caller, 1..threads()-1 for workers.
  using Task = void (*)(void* context, int index, int thread);
  // How long a waiting thread polls before it sleeps.
  static constexpr int kSpinMicroseconds = 100;

  // threads >= 1 in total, the caller included.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs task for every index in [0, count) on threads [0, use) and returns when all are done.
  // A worker that has not woken up yet when the others finished is not waited for. Tasks must
  // not throw. One caller at a time.
  void run(int count, int use, Task task, void* context);

 private:
  void work(int thread);
  // Takes and runs indices of generation `generation` until none are left.
  void drain(int thread, std::uint32_t generation);
  // Waits until generation_ differs from `seen` or the pool stops; returns false on stop.
  bool wait_for_run(std::uint32_t seen);

  std::vector<std::thread> workers_;
  std::mutex mutex_;  // guards the sleeping side of both waits
  std::condition_variable wake_, done_;
  // Published with release order after task_, context_, count_ and use_ of the run are set.
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<bool> stop_{false};
  std::atomic<int> use_{0};
  Task task_ = nullptr;                     // set before the generation's ticket is published, read by
  void* context_ = nullptr;                 // ticket holders only
  std::atomic<int> count_{0};               // read by workers that may be a generation behind
  std::atomic<std::uint64_t> ticket_{0};    // generation << 32 | next index
  std::atomic<int> finished_{0};            // tasks of the current generation completed
  std::atomic<bool> caller_sleeps_{false};  // the caller waits on done_: the last task notifies
};

}  // namespace pushgn::kernels
