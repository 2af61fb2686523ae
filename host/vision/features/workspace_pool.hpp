// WorkspacePool: reusable scratch buffers for the detectors, shared by all calling threads.
#pragma once
#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace uav::features {

/// Keeps up to `kKept` idle T between calls so that big images are not allocated (and their
/// pages first touched, which is slow on virtual machines) on every call. Each concurrent call
/// gets a T of its own; contents are scratch, never results. Thread-safe.
template <class T, std::size_t kKept = 4>
class WorkspacePool {
 public:
  /// A T borrowed for the lifetime of the lease, given back on destruction.
  class Lease {
   public:
    Lease(WorkspacePool& pool, std::unique_ptr<T> w) : pool_(pool), w_(std::move(w)) {}
    ~Lease() { pool_.give_back(std::move(w_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    T& operator*() { return *w_; }
    T* operator->() { return w_.get(); }

   private:
    WorkspacePool& pool_;
    std::unique_ptr<T> w_;
  };

  Lease acquire() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.empty()) return Lease(*this, std::make_unique<T>());
    std::unique_ptr<T> w = std::move(idle_.back());
    idle_.pop_back();
    return Lease(*this, std::move(w));
  }

 private:
  void give_back(std::unique_ptr<T> w) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.size() < kKept) idle_.push_back(std::move(w));
  }

  std::mutex mutex_;
  std::vector<std::unique_ptr<T>> idle_;
};

}  // namespace uav::features
