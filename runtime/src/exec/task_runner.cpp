// Task runners (see task_runner.hpp).
#include "exec/task_runner.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include "pushgn/kernels/thread_pool.hpp"

namespace pushgn::detail {

struct SharedTaskPool {
  explicit SharedTaskPool(int threads) : pool(threads) {}
  std::mutex busy;  // held by the call that runs on the pool
  kernels::ThreadPool pool;
};

namespace {

// The process-wide pool of `threads` threads, made on first use. Pools stay (their workers
// asleep when idle) until exit; a program asks for few distinct counts.
std::shared_ptr<SharedTaskPool> shared_pool(int threads) {
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<SharedTaskPool>> pools;
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<SharedTaskPool>& p = pools[threads];
  if (!p) p = std::make_shared<SharedTaskPool>(threads);
  return p;
}

// A caller's pool runs exactly `stripes` tasks; stripe s takes indices s, s + stripes, ... with
// slot s, so no slot is used twice at once however the pool schedules them.
struct Stripes {
  int count, stripes;
  TaskRunner::Task task;
  void* context;
};

void run_stripe(void* context, int stripe) {
  const Stripes& s = *static_cast<const Stripes*>(context);
  for (int i = stripe; i < s.count; i += s.stripes) s.task(s.context, i, stripe);
}

}  // namespace

TaskRunner::TaskRunner(int threads, const CallerThreadPool& caller_pool) : caller_pool_(caller_pool) {
  if (caller_pool_.parallel_for != nullptr) {
    slots_ = std::max(1, caller_pool_.concurrency);
  } else if (threads > 1) {
    shared_ = shared_pool(threads);
    slots_ = threads;
  }
}

void TaskRunner::run(int count, Task task, void* context) const {
  if (count <= 0) return;
  if (caller_pool_.parallel_for != nullptr && count > 1 && slots_ > 1) {
    Stripes s{count, std::min(count, slots_), task, context};
    caller_pool_.parallel_for(caller_pool_.pool, s.stripes, &run_stripe, &s);
    return;
  }
  if (shared_ && count > 1) {
    std::unique_lock<std::mutex> lock(shared_->busy, std::try_to_lock);
    if (lock.owns_lock()) {
      shared_->pool.run(count, std::min(count, slots_), task, context);
      return;
    }
  }
  for (int i = 0; i < count; ++i) task(context, i, 0);
}

}  // namespace pushgn::detail
