// Frame sources of `uavision fly`: the simulator (rendered at the pose the autopilot reports)
// and the recorded or live sources of `sequence` fed through a latest-wins queue; every frame
// carries its capture time on the local steady clock.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "fly_course.hpp"
#include "frame_source.hpp"
#include "realtime_feed.hpp"
#include "uav/mavlink_pose.hpp"

namespace uav::cli {

/// A frame as `fly` processes it.
struct LiveFrame {
  SourceFrame frame;
  double capture_s = 0;  ///< steady_seconds() of the capture (the render pose's time for --sim)
  /// --sim: seconds the renderer took after the stamp (a camera's frame is ready at capture;
  /// the latency target excludes rendering); 0 for other sources.
  double render_s = 0;
};

/// Frames, newest first: processing that falls behind gets the latest frame.
class LiveSource {
 public:
  virtual ~LiveSource() = default;
  /// Waits up to `timeout_s` for a frame not returned yet; false on timeout or at the end
  /// (ended() tells which). Rethrows an error of the producer.
  virtual bool next(LiveFrame& f, double timeout_s) = 0;
  virtual bool ended() const = 0;
  virtual std::size_t produced() const = 0;  ///< frames made so far
  virtual std::size_t dropped() const = 0;   ///< frames replaced before processing took them
};

/// Renders the course's stereo pair on its own thread, as fast as it goes, each at the newest
/// pose of `poses` (nothing before the first pose) and stamped with that pose's time; one ray
/// per pixel, one thread (the other core is the pipeline's).
std::unique_ptr<LiveSource> sim_source(const SimCourse& course, const MavlinkPoseTracker& poses);

/// A FrameSource read at `fps` (a camera: as fast as it delivers when fps is 0) by the
/// RealtimeFeed; the capture time is the frame's arrival.
std::unique_ptr<LiveSource> feed_source(std::unique_ptr<FrameSource> source, double fps);

}  // namespace uav::cli
