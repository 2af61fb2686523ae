// RealtimeFeed: frames of a FrameSource delivered at a fixed camera rate by a producer thread
// through a bounded queue in which the latest frame wins (the `uavision sequence --realtime`
// mode).
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "frame_source.hpp"

namespace uav::cli {

/// A frame as handed to processing, with the time it arrived (was put in the queue).
struct ArrivedFrame {
  SourceFrame frame;
  std::chrono::steady_clock::time_point arrival;
};

/// Reads `source` on its own thread and makes frame k arrive at start + k / fps (steady clock;
/// later when reading it took longer). An arriving frame that finds the queue full replaces
/// the oldest waiting frame, which counts as dropped: processing that falls behind always gets
/// the newest frames. The source is used only by the producer thread until the feed ends.
class RealtimeFeed {
 public:
  /// Starts the producer. `fps` > 0, `capacity` >= 1; at most `max_frames` frames are read
  /// (0 = all). Throws Error{InvalidArgument} for bad values.
  RealtimeFeed(FrameSource& source, double fps, std::size_t capacity, std::size_t max_frames);
  /// Stops the producer (at its next frame or wait) and joins it.
  ~RealtimeFeed();
  RealtimeFeed(const RealtimeFeed&) = delete;
  RealtimeFeed& operator=(const RealtimeFeed&) = delete;

  /// The oldest waiting frame; blocks until one arrives. False once the source is exhausted
  /// and the queue is empty. Rethrows an error the producer met (after the frames before it).
  bool pop(ArrivedFrame& out);
  /// Frames that arrived so far (queued, taken or dropped).
  std::size_t arrived() const;
  /// Frames replaced in the queue before processing took them.
  std::size_t dropped() const;

 private:
  void produce();

  FrameSource& source_;
  const std::chrono::duration<double> period_;
  const std::size_t capacity_, max_frames_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<ArrivedFrame> queue_;
  std::size_t arrived_ = 0, dropped_ = 0;
  bool done_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread producer_;
};

}  // namespace uav::cli
