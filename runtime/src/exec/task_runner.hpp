// Where an executor's chunk tasks run: a process-wide pool shared by every Predictor that asks
// for the same thread count, a pool the caller owns (PredictorOptions::caller_pool), or the
// calling thread alone (threads = 1). N Predictors on N threads of a program therefore no longer
// start N pools of all cores each.
#pragma once

#include <memory>

#include "pushgn/model.hpp"

namespace pushgn::detail {

struct SharedTaskPool;  // a process-wide pool and the lock of the call running on it

class TaskRunner {
 public:
  // task(context, index, slot): slot in [0, slots()) names the workspace the task may use; no
  // two tasks with the same slot run at once.
  using Task = void (*)(void* context, int index, int slot);

  // threads >= 1 (1: the calling thread only); a caller_pool with parallel_for set wins.
  TaskRunner(int threads, const CallerThreadPool& caller_pool);

  // Workspaces a run may use at once.
  int slots() const { return slots_; }
  // Runs task for every index in [0, count) and returns when all are done. Tasks must not throw.
  // A shared pool busy with another Predictor's call runs this one on the calling thread: no
  // caller waits for another, and the results are the same bytes either way.
  void run(int count, Task task, void* context) const;

 private:
  std::shared_ptr<SharedTaskPool> shared_;  // null: the caller's pool, or the calling thread
  CallerThreadPool caller_pool_;
  int slots_ = 1;
};

}  // namespace pushgn::detail
