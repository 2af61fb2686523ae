// The vehicle's pose from MAVLink: local NED position and attitude interpolated at a local
// time, with the autopilot's time base mapped to the local clock.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "uav/mavlink_receive.hpp"

namespace uav {

/// A pose of the vehicle body (FRD) in the autopilot's local NED frame.
struct VehiclePose {
  Eigen::Isometry3d body_to_ned = Eigen::Isometry3d::Identity();
  /// How far the asked time lies beyond the newest position or attitude sample, seconds
  /// (0 when both bracket it).
  double age_s = 0;
  double local_s = 0;  ///< the local time (steady_seconds()) the pose is for
};

/// Tracks the autopilot's time base and its pose messages. Thread-safe.
///
/// Time: remote (autopilot boot) time = local time + offset. With TIMESYNC answers to
/// timesync_request() (PX4 and ArduPilot answer): offset = tc1 - (ts1 + t_rx) / 2, smoothed
/// (1/8 of each new sample whose round trip is under 50 ms). Without them: from arrival times,
/// offset = the largest (remote stamp - arrival time) of the last 5 s, the sample least
/// delayed by the link. A remote time that goes back by more than 1 s (the autopilot
/// restarted) resets the offset and the history (`resets` counts it).
///
/// Pose: LOCAL_POSITION_NED and ATTITUDE_QUATERNION (time_boot_ms), or ODOMETRY (time_usec;
/// frame_id MAV_FRAME_LOCAL_NED or MAV_FRAME_LOCAL_FRD, other frames ignored), kept for the
/// last 3 s of remote time. The Euler ATTITUDE message (what ArduPilot streams by default) is
/// the attitude until the first ATTITUDE_QUATERNION or ODOMETRY arrives; from then on it is
/// ignored (the quaternion has no gimbal-lock ambiguity) and its samples are dropped, until an
/// autopilot restart starts the choice again. Non-finite positions and angles are ignored;
/// pose_at() interpolates position linearly and attitude by slerp between the samples around the
/// asked time, and holds the newest sample beyond them.
class MavlinkPoseTracker {
 public:
  /// Feeds one message that arrived at `arrival_s` (steady_seconds()). Returns the TIMESYNC
  /// answer to send when `m` is the autopilot's request (tc1 = 0).
  std::optional<mavlink::Timesync> on_message(const mavlink::Message& m, double arrival_s);
  /// A TIMESYNC request for now (tc1 = 0, ts1 = local time in ns).
  mavlink::Timesync timesync_request(double now_s);

  /// The pose at local time `local_s`; nullopt until both a position and an attitude came.
  std::optional<VehiclePose> pose_at(double local_s) const;
  /// The newest pose: at the later of the newest position and attitude samples.
  std::optional<VehiclePose> latest() const;
  /// `local_s` in the autopilot's time base, microseconds; nullopt before any stamped message.
  std::optional<std::uint64_t> remote_usec(double local_s) const;
  /// "timesync", "arrival" or "none".
  std::string time_source() const;
  /// Where the attitude comes from: "quaternion" (ATTITUDE_QUATERNION or ODOMETRY), "euler"
  /// (ATTITUDE) or "none".
  std::string attitude_source() const;
  std::uint64_t resets() const;

 private:
  struct Sample {
    double t;  // remote seconds
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
  };
  void stamped(double remote_s, double arrival_s);
  std::optional<VehiclePose> pose_at_remote(double remote_s, double local_s) const;
  void trim(std::deque<Sample>& d) const;
  double offset_locked() const;  // remote - local, s; needs a stamp or a sync

  mutable std::mutex mutex_;
  std::deque<Sample> positions_, attitudes_;
  std::deque<std::pair<double, double>> arrivals_;  // (arrival_s, remote - arrival)
  std::optional<double> sync_offset_s_;             // from TIMESYNC
  double last_request_s_ = -1;
  double newest_remote_s_ = -1e300;
  std::uint64_t resets_ = 0;
  enum class AttitudeFrom { None, Euler, Quaternion } attitude_from_ = AttitudeFrom::None;
};

}  // namespace uav
