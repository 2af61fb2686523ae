// parallel_tasks: runs n independent tasks on a few std::threads (the features' CPU work).
#pragma once
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "util/parallel.hpp"

namespace uav::util {

/// Threads the features code uses: thread_budget() (the hardware concurrency unless
/// a ScopedThreadBudget caps it on this thread).
inline int worker_count() {
  return thread_budget();
}

/// Calls task(i) for every i in [0, n), on up to worker_count() threads (the caller's among
/// them) taking indices in increasing order. Tasks must write disjoint outputs; the first
/// exception thrown by a task is rethrown after all threads have stopped.
template <class Task>
void parallel_tasks(int n, Task&& task) {
  const int threads = std::min(n, worker_count());
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) task(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace uav::util
