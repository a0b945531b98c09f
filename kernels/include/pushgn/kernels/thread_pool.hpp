// A fixed set of worker threads that run indexed tasks; the calling thread works too. Workers
// sleep between runs (no spinning: a loaded 2-core machine stays usable). The runtime's executor
// and the native trainer run their kernels on one.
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

  // threads >= 1 in total, the caller included.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs task for every index in [0, count) on threads [0, use) and returns when all are done.
  // A worker that has not woken up yet when the others finished is not waited for. Tasks must
  // not throw.
  void run(int count, int use, Task task, void* context);

 private:
  void work(int thread);
  // Takes and runs indices of generation `generation` until none are left.
  void drain(int thread, std::uint32_t generation);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint32_t generation_ = 0;          // guarded by mutex_
  bool stop_ = false;                     // guarded by mutex_
  int use_ = 0;                           // guarded by mutex_
  Task task_ = nullptr;                   // set before the generation's ticket is published, read by
  void* context_ = nullptr;               // ticket holders only
  std::atomic<int> count_{0};             // read by workers that may be a generation behind
  std::atomic<std::uint64_t> ticket_{0};  // generation << 32 | next index
  std::atomic<int> finished_{0};          // tasks of the current generation completed
};

}  // namespace pushgn::kernels
