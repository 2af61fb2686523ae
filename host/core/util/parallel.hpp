// util::parallel_bands: the library's thread pool; splits row loops (the CPU fallbacks, the
// stereo bands) over a persistent pool of std::threads, within a per-thread budget.
#pragma once
#include <algorithm>
#include <atomic>
#include <functional>

namespace uav::util {

/// Runs fn(y0, y1) over [0, rows) split into `bands` consecutive bands of near-equal height
/// (bands is clamped to 1..rows), concurrently: the calling thread and the pool's workers
/// (hardware_concurrency - 1 of them, started on first use) take bands as they become free,
/// and the call returns when all are done. Safe to call from many threads at once and from
/// inside fn. An exception thrown by fn is rethrown here (the first one). A caller waiting for
/// bands others run takes bands of the jobs nested in its own meanwhile (so a task that splits
/// its own work, fn calling parallel_bands, gets every idle thread, the waiting caller's too),
/// never those of a sibling or unrelated job: fn may keep thread-local scratch across a nested
/// call, which a band of another call of the same function would overwrite.
/// Idle workers, and a waiting caller with nothing to take, poll for up to 40 us
/// (UAV_POOL_SPIN_US) before they sleep: a pipeline of short parallel stages hands its next job
/// over without a thread wake-up.
void parallel_bands(int rows, int bands, const std::function<void(int y0, int y1)>& fn);

/// Number of threads parallel_bands can use (workers + the caller), at least 1; 1 while a
/// ScopedThreadBudget of 1 is active on the calling thread.
int parallel_threads();

/// Threads a CPU op called from this thread may use: the hardware concurrency (at least 1),
/// capped by the innermost ScopedThreadBudget active on this thread. parallel_bands,
/// parallel_rows, the features' parallel_tasks and the matcher all read it.
int thread_budget();

/// Caps thread_budget() on the constructing thread for its lifetime (budgets of 0 or less mean
/// 1). Used by pipelines running branches concurrently so each branch stays on its own core.
/// Not copyable; restores the previous cap when destroyed.
class SharedThreadBudget;

class ScopedThreadBudget {
 public:
  explicit ScopedThreadBudget(int threads);
  /// Caps thread_budget() at `shared`'s current share, read at each call (so it can grow while
  /// this scope is active).
  explicit ScopedThreadBudget(const SharedThreadBudget& shared);
  ~ScopedThreadBudget();
  ScopedThreadBudget(const ScopedThreadBudget&) = delete;
  ScopedThreadBudget& operator=(const ScopedThreadBudget&) = delete;

 private:
  int previous_;
  const SharedThreadBudget* previous_shared_;
};

/// Threads shared by `runners` threads that work concurrently (the scheduler's task runners):
/// each active runner may use total / active of them (at least 1), so when a runner has no work
/// left and leaves, the CPU ops the others start afterwards use its threads too.
class SharedThreadBudget {
 public:
  SharedThreadBudget(int total, int runners) : total_(std::max(1, total)), active_(runners) {}
  /// Threads for one active runner: total / active, at least 1.
  int share() const { return std::max(1, total_ / std::max(1, active_.load())); }
  /// One runner is done.
  void leave() { active_.fetch_sub(1); }

 private:
  int total_;
  std::atomic<int> active_;
};

}  // namespace uav::util
