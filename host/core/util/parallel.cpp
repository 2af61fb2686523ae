// parallel_bands: a fixed pool of worker threads claiming bands of queued jobs under one
// mutex; the caller works on its own job too, so nested or concurrent calls cannot deadlock.
#include "util/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "util/trace.hpp"

namespace uav::util {

namespace {

/// How long an idle thread polls before it sleeps: UAV_POOL_SPIN_US microseconds (0..100000),
/// read once; 40 without it.
std::chrono::microseconds spin_time() {
  static const std::chrono::microseconds t = [] {
    constexpr long kDefault = 40, kMax = 100000;
    const char* s = std::getenv("UAV_POOL_SPIN_US");
    if (!s || !*s) return std::chrono::microseconds(kDefault);
    char* end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (*end != '\0' || v < 0 || v > kMax) {
      std::cerr << "uavision: warning: UAV_POOL_SPIN_US=" << s << " is not 0.." << kMax
                << " microseconds; using " << kDefault << "\n";
      return std::chrono::microseconds(kDefault);
    }
    return std::chrono::microseconds(v);
  }();
  return t;
}

/// Polls `ready` for up to spin_time() before the caller sleeps on a condition variable: a
/// fork-join pipeline posts its next job, or finishes its last band, within microseconds,
/// while waking a sleeping thread (a futex and, in a VM, an interrupt to an idle virtual CPU,
/// which a busy host may take milliseconds to run again) can cost tens of them or more.
template <class Ready>
void spin_until(Ready ready) {
  const auto end = std::chrono::steady_clock::now() + spin_time();
  for (int i = 1;; ++i) {
    if (ready()) return;
    if (i % 64 == 0) {
      if (std::chrono::steady_clock::now() > end) return;
      std::this_thread::yield();  // a thread that wants this core (a busy machine) gets it
    }
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

// A job's fields are guarded by the pool mutex. A thread touches a job only while it holds
// the mutex and finds the job queued, or while it runs a band it claimed: the caller waits
// for every claimed band before it takes the job out of the queue.
struct Job {
  const std::function<void(int, int)>* fn = nullptr;
  const Job* parent = nullptr;  // the job whose band posted this one (null: posted outside any)
  int rows = 0, bands = 0;
  int next = 0;               // next band to claim
  std::atomic<int> done = 0;  // bands finished (written under the mutex, polled without it)
  std::exception_ptr error;
};

/// The job whose band this thread runs now (innermost), or null.
thread_local const Job* t_running = nullptr;

class Pool {
 public:
  Pool() {
    const int hw = int(std::thread::hardware_concurrency());
    const int workers = std::clamp(hw - 1, 0, 15);
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  int threads() const { return int(threads_.size()) + 1; }

  void run(Job& job) {
    job.parent = t_running;
    std::unique_lock<std::mutex> lock(mutex_);
    queue_.push_back(&job);
    posted_.fetch_add(1, std::memory_order_release);
    wake_.notify_all();
    while (job.next < job.bands) run_band(job, lock);
    // Until the bands others run are done, help with the jobs nested in this one: a band of
    // this job may be waiting on a job it posted itself (a task that splits its own work),
    // which this thread would otherwise leave to the rest of the pool. Never a job from
    // outside it: this thread is still inside the band that called us, and a band of a sibling
    // or unrelated job run here could re-enter that band's function and its thread-local
    // scratch, which the caller still uses.
    const TraceSpan waiting("pool.wait");
    while (job.done != job.bands) {
      if (Job* other = claimable(&job)) {
        run_band(*other, lock);
        continue;
      }
      const unsigned seen = posted_.load(std::memory_order_relaxed);
      lock.unlock();
      spin_until([&] {
        return job.done.load(std::memory_order_acquire) == job.bands ||
               posted_.load(std::memory_order_acquire) != seen;
      });
      lock.lock();
      wake_.wait(lock, [&] { return job.done == job.bands || claimable(&job) != nullptr; });
    }
    queue_.erase(std::find(queue_.begin(), queue_.end(), &job));
    if (job.error) std::rethrow_exception(job.error);
  }

 private:
  /// Claims the next band of `job` and runs it without the lock (held on entry and exit).
  void run_band(Job& job, std::unique_lock<std::mutex>& lock) {
    const int b = job.next++;
    const long rows = job.rows;
    lock.unlock();
    const Job* const outer = t_running;
    t_running = &job;
    std::exception_ptr error;
    try {
      const TraceSpan span("pool.band");
      (*job.fn)(int(rows * b / job.bands), int(rows * (b + 1) / job.bands));
    } catch (...) {
      error = std::current_exception();
    }
    t_running = outer;
    lock.lock();
    if (error && !job.error) job.error = error;
    // The job's caller may be waiting on wake_ (helping others meanwhile).
    if (++job.done == job.bands) wake_.notify_all();
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      Job* job = nullptr;
      if (!stop_ && !claimable()) {
        const unsigned seen = posted_.load(std::memory_order_relaxed);
        lock.unlock();
        spin_until([&] { return posted_.load(std::memory_order_acquire) != seen; });
        lock.lock();
      }
      wake_.wait(lock, [&] { return stop_ || (job = claimable()) != nullptr; });
      if (stop_) return;
      run_band(*job, lock);
    }
  }

  /// A queued job with bands left to claim (mutex held); with `within`, only one nested in
  /// it (posted by a band of it, or of a job nested in it). A nested job's ancestors are alive
  /// while it is queued: each waits in a band for the one below it.
  Job* claimable(const Job* within = nullptr) const {
    for (Job* j : queue_) {
      if (j->next >= j->bands) continue;
      if (!within) return j;
      for (const Job* a = j->parent; a; a = a->parent)
        if (a == within) return j;
    }
    return nullptr;
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<unsigned> posted_ = 0;  // jobs ever queued: what a spinning worker watches
  std::deque<Job*> queue_;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

Pool& pool() {
  static Pool p;
  return p;
}

thread_local int t_budget = 0;                              // 0: no cap
thread_local const SharedThreadBudget* t_shared = nullptr;  // set: the cap is its share

}  // namespace

int thread_budget() {
  const int hw = std::max(1, int(std::thread::hardware_concurrency()));
  const int cap = t_shared ? t_shared->share() : t_budget;
  return cap > 0 ? std::min(hw, cap) : hw;
}

ScopedThreadBudget::ScopedThreadBudget(int threads)
    : previous_(t_budget), previous_shared_(t_shared) {
  t_budget = std::max(1, threads);
  t_shared = nullptr;
}

ScopedThreadBudget::ScopedThreadBudget(const SharedThreadBudget& shared)
    : previous_(t_budget), previous_shared_(t_shared) {
  t_shared = &shared;
}

ScopedThreadBudget::~ScopedThreadBudget() {
  t_budget = previous_;
  t_shared = previous_shared_;
}

int parallel_threads() {
  return thread_budget() == 1 ? 1 : pool().threads();
}

void parallel_bands(int rows, int bands, const std::function<void(int, int)>& fn) {
  if (rows <= 0) return;
  bands = std::clamp(bands, 1, rows);
  if (bands == 1 || parallel_threads() == 1) {
    fn(0, rows);
    return;
  }
  Job job;
  job.fn = &fn;
  job.rows = rows;
  job.bands = bands;
  pool().run(job);
}

}  // namespace uav::util
