// RealtimeFeed: the paced producer thread and the latest-wins bounded queue.
#include "realtime_feed.hpp"

#include <cmath>
#include <utility>

#include "uav/error.hpp"

namespace uav::cli {

namespace {

std::chrono::duration<double> period_of(double fps) {
  if (!(fps > 0) || !std::isfinite(fps))
    throw Error(ErrorCode::InvalidArgument, "--realtime: the frame rate must be > 0");
  return std::chrono::duration<double>(1.0 / fps);
}

}  // namespace

RealtimeFeed::RealtimeFeed(FrameSource& source, double fps, std::size_t capacity,
                           std::size_t max_frames)
    : source_(source), period_(period_of(fps)), capacity_(capacity), max_frames_(max_frames) {
  if (capacity < 1) throw Error(ErrorCode::InvalidArgument, "--queue: the capacity must be >= 1");
  producer_ = std::thread([this] { produce(); });
}

RealtimeFeed::~RealtimeFeed() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  producer_.join();
}

void RealtimeFeed::produce() {
  const auto start = std::chrono::steady_clock::now();
  try {
    for (std::size_t k = 0; max_frames_ == 0 || k < max_frames_; ++k) {
      ArrivedFrame f;
      if (!source_.next(f.frame)) break;
      const auto due =
          start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period_ * k);
      std::unique_lock<std::mutex> lock(mutex_);
      if (changed_.wait_until(lock, due, [this] { return stop_; })) return;
      f.arrival = std::chrono::steady_clock::now();
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(f));
      ++arrived_;
      lock.unlock();
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
}

bool RealtimeFeed::pop(ArrivedFrame& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !queue_.empty() || done_; });
  if (!queue_.empty()) {
    out = std::move(queue_.front());
    queue_.pop_front();
    return true;
  }
  if (error_) std::rethrow_exception(error_);
  return false;
}

std::size_t RealtimeFeed::arrived() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arrived_;
}

std::size_t RealtimeFeed::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace uav::cli
