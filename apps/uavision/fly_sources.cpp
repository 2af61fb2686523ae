// sim_source: a render thread with a one-frame latest-wins slot; feed_source: RealtimeFeed.
#include "fly_sources.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>

#include "uav/mavlink_connection.hpp"

namespace uav::cli {

namespace {

constexpr double kSmoothing = 0.2;  // weight of a new sample in the period and render estimates
/// Longest wait of the renderer for a pose that arrives after its turn (PX4 streams the
/// attitude at 50 Hz, ArduPilot's default streams at 10 Hz).
constexpr double kPoseWaitS = 0.12;

/// The simulated camera. Its render thread runs at the process's own priority: lowered to nice
/// 19, it stood in for a camera that costs nothing only on an idle machine; beside any other
/// work it starved and the loop fell to about 1 frame a second (bench/README.md, "Session 14:
/// the bounds on a quiet machine").
class SimSource : public LiveSource {
 public:
  SimSource(const SimCourse& course, const MavlinkPoseTracker& poses)
      : course_(course), poses_(poses) {
    options_.threads = 1;  // leave the other core to processing
    options_.supersample = 1;
    options_.noise_sigma = course.noise_sigma;
    thread_ = std::thread([this] { run(); });
  }
  ~SimSource() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }

  bool next(LiveFrame& f, double timeout_s) override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (last_take_s_ > 0 && !asked_since_take_) {  // the caller's time with the last frame
      process_s_ += kSmoothing * (std::min(steady_seconds() - last_take_s_, 1.0) - process_s_);
      asked_since_take_ = true;
    }
    changed_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [this] { return slot_.has_value() || error_; });
    if (error_) std::rethrow_exception(error_);
    if (!slot_) return false;
    f = std::move(*slot_);
    slot_.reset();
    last_take_s_ = steady_seconds();
    asked_since_take_ = false;
    changed_.notify_all();
    return true;
  }
  bool ended() const override { return false; }
  std::size_t produced() const override { return produced_; }
  std::size_t dropped() const override { return dropped_; }

 private:
  /// Renders just in time: once the last frame was taken, waits until the caller is expected
  /// to ask again (its processing time, measured from take to the next call) less the render
  /// time, so that a frame waits as little as possible between its stamp and its processing.
  /// False when stopping.
  bool wait_for_turn() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !slot_ || stop_; });
    if (stop_) return false;
    const double start = last_take_s_ + process_s_ - render_est_s_;
    const double wait = std::min(start - steady_seconds(), 1.0);
    if (wait > 0)
      changed_.wait_for(lock, std::chrono::duration<double>(wait), [this] { return stop_; });
    return !stop_;
  }

  /// The pose the next frame is rendered from: the first one to arrive once it is this
  /// frame's turn (the camera exposes when the pose is known, as a camera triggered with the
  /// autopilot's pose stream would), or the newest after kPoseWaitS; nullopt while there is
  /// none newer than `last_s`. Without the wait a frame's stamp would be the pose's, on
  /// average half a pose period before the render began.
  std::optional<VehiclePose> fresh_pose(double last_s) {
    const double turn = steady_seconds();
    // A sample newer than the newest at the turn (by its own stamp: no clock mapping involved).
    const std::optional<VehiclePose> at_turn = poses_.latest();
    const double seen = at_turn ? at_turn->local_s : -1e300;
    for (;;) {
      std::optional<VehiclePose> pose = poses_.latest();
      const bool newer = pose && pose->local_s > last_s;
      if (newer && (pose->local_s > seen || steady_seconds() - turn >= kPoseWaitS)) return pose;
      if (!newer && steady_seconds() - turn >= kPoseWaitS) return std::nullopt;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (changed_.wait_for(lock, std::chrono::milliseconds(1), [this] { return stop_; }))
          return std::nullopt;
      }
    }
  }

  void run() {
    double last_pose_s = -1;
    try {
      for (std::size_t index = 0;; ++index) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (stop_) return;
        }
        if (!wait_for_turn()) return;
        const std::optional<VehiclePose> pose = fresh_pose(last_pose_s);
        if (!pose) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          --index;
          continue;
        }
        last_pose_s = pose->local_s;
        const double render_start = steady_seconds();
        synth::SynthCamera cam = course_.camera;
        cam.pose = ned_to_synth(pose->body_to_ned * course_.camera_to_body);
        options_.noise_seed = unsigned(index * 2 + 1);
        synth::SynthStereo s = synth::render_stereo(course_.scene, cam, options_);
        LiveFrame f;
        f.frame.index = index;
        f.frame.left = s.left.image;
        f.frame.right = s.right.image;
        f.frame.time_s = pose->local_s;
        f.frame.name = "sim " + std::to_string(index);
        f.capture_s = pose->local_s;
        f.render_s = steady_seconds() - std::max(pose->local_s, render_start);
        const double render_took = steady_seconds() - render_start;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          render_est_s_ += kSmoothing * (render_took - render_est_s_);
          if (slot_) ++dropped_;
          slot_ = std::move(f);
          ++produced_;
        }
        changed_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      changed_.notify_all();
    }
  }

  const SimCourse course_;
  const MavlinkPoseTracker& poses_;
  synth::RenderOptions options_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<LiveFrame> slot_;
  std::atomic<std::size_t> produced_{0}, dropped_{0};
  double last_take_s_ = 0, process_s_ = 0, render_est_s_ = 0;  // guarded by mutex_
  bool asked_since_take_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

constexpr double kCameraFps = 1000;  // no pacing: the camera's read blocks until a frame

class FeedSource : public LiveSource {
 public:
  FeedSource(std::unique_ptr<FrameSource> source, double fps)
      : source_(std::move(source)), feed_(*source_, fps > 0 ? fps : kCameraFps, 1, 0) {}

  bool next(LiveFrame& f, double) override {
    ArrivedFrame a;
    if (!feed_.pop(a)) {
      ended_ = true;
      return false;
    }
    f.frame = std::move(a.frame);
    f.capture_s = std::chrono::duration<double>(a.arrival.time_since_epoch()).count();
    return true;
  }
  bool ended() const override { return ended_; }
  std::size_t produced() const override { return feed_.arrived(); }
  std::size_t dropped() const override { return feed_.dropped(); }

 private:
  std::unique_ptr<FrameSource> source_;
  RealtimeFeed feed_;
  bool ended_ = false;
};

}  // namespace

std::unique_ptr<LiveSource> sim_source(const SimCourse& course, const MavlinkPoseTracker& poses) {
  return std::make_unique<SimSource>(course, poses);
}

std::unique_ptr<LiveSource> feed_source(std::unique_ptr<FrameSource> source, double fps) {
  return std::make_unique<FeedSource>(std::move(source), fps);
}

}  // namespace uav::cli
