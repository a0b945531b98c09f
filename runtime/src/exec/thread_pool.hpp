// A fixed set of worker threads that run indexed tasks; the calling thread works too.
// Which thread runs which index is not fixed, so tasks must not depend on it for their results.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace pushgn::detail {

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
  // Tasks must not throw.
  void run(int count, int use, Task task, void* context);

 private:
  void work(int thread);
  void drain(int thread);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  int busy_ = 0;  // workers not yet finished with the current generation
  Task task_ = nullptr;
  void* context_ = nullptr;
  int count_ = 0, use_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace pushgn::detail
