// MavlinkPoseTracker: time-base mapping (TIMESYNC or arrival times) and pose interpolation.
#include "uav/mavlink_pose.hpp"

#include <algorithm>
#include <cmath>

namespace uav {

namespace {

constexpr double kHistoryS = 3.0;
constexpr double kArrivalWindowS = 5.0;
constexpr double kResetJumpS = 1.0;
constexpr double kMaxRoundTripS = 0.05;
constexpr double kSyncGain = 1.0 / 8;
constexpr std::uint8_t kFrameLocalNed = 1, kFrameLocalFrd = 20;

Eigen::Quaterniond quat(const float q[4]) {
  Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
  const double n = r.norm();
  return n > 1e-6 && std::isfinite(n) ? r.normalized() : Eigen::Quaterniond::Identity();
}

bool finite3(float x, float y, float z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

/// Body FRD to NED of the aeronautical Euler angles: Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond euler_zyx(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace

void MavlinkPoseTracker::trim(std::deque<Sample>& d) const {
  while (!d.empty() && d.front().t < newest_remote_s_ - kHistoryS) d.pop_front();
}

void MavlinkPoseTracker::stamped(double remote_s, double arrival_s) {
  if (remote_s < newest_remote_s_ - kResetJumpS) {  // the autopilot restarted
    positions_.clear();
    attitudes_.clear();
    arrivals_.clear();
    sync_offset_s_.reset();
    attitude_from_ = AttitudeFrom::None;
    newest_remote_s_ = -1e300;
    ++resets_;
  }
  newest_remote_s_ = std::max(newest_remote_s_, remote_s);
  arrivals_.emplace_back(arrival_s, remote_s - arrival_s);
  while (!arrivals_.empty() && arrivals_.front().first < arrival_s - kArrivalWindowS)
    arrivals_.pop_front();
}

std::optional<mavlink::Timesync> MavlinkPoseTracker::on_message(const mavlink::Message& m,
                                                                double arrival_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto insert = [this](std::deque<Sample>& d, const Sample& s) {
    auto at = std::upper_bound(d.begin(), d.end(), s.t,
                               [](double t, const Sample& x) { return t < x.t; });
    d.insert(at, s);
    trim(d);
  };
  // The quaternion messages replace Euler samples for good (see the header).
  auto quaternion_attitude = [this] {
    if (attitude_from_ == AttitudeFrom::Euler) attitudes_.clear();
    attitude_from_ = AttitudeFrom::Quaternion;
  };
  if (auto a = mavlink::decode_attitude_quaternion(m)) {
    const double t = a->time_boot_ms * 1e-3;
    stamped(t, arrival_s);
    quaternion_attitude();
    insert(attitudes_, {t, Eigen::Vector3d::Zero(), quat(a->q)});
  } else if (auto e = mavlink::decode_attitude(m)) {
    if (!finite3(e->roll, e->pitch, e->yaw)) return std::nullopt;
    const double t = e->time_boot_ms * 1e-3;
    stamped(t, arrival_s);
    if (attitude_from_ == AttitudeFrom::Quaternion) return std::nullopt;
    attitude_from_ = AttitudeFrom::Euler;
    insert(attitudes_, {t, Eigen::Vector3d::Zero(), euler_zyx(e->roll, e->pitch, e->yaw)});
  } else if (auto p = mavlink::decode_local_position_ned(m)) {
    if (!finite3(p->x, p->y, p->z)) return std::nullopt;
    const double t = p->time_boot_ms * 1e-3;
    stamped(t, arrival_s);
    insert(positions_, {t, Eigen::Vector3d(p->x, p->y, p->z), Eigen::Quaterniond::Identity()});
  } else if (auto o = mavlink::decode_odometry(m)) {
    if (o->frame_id != kFrameLocalNed && o->frame_id != kFrameLocalFrd) return std::nullopt;
    if (!finite3(o->x, o->y, o->z)) return std::nullopt;
    const double t = o->time_usec * 1e-6;
    stamped(t, arrival_s);
    insert(positions_, {t, Eigen::Vector3d(o->x, o->y, o->z), Eigen::Quaterniond::Identity()});
    quaternion_attitude();
    insert(attitudes_, {t, Eigen::Vector3d::Zero(), quat(o->q)});
  } else if (auto ts = mavlink::decode_timesync(m)) {
    const double local_ns = arrival_s * 1e9;
    if (ts->tc1 == 0) {  // the autopilot asks: answer with our time
      mavlink::Timesync answer;
      answer.tc1 = static_cast<std::int64_t>(local_ns);
      answer.ts1 = ts->ts1;
      answer.target_system = m.sysid;
      answer.target_component = m.compid;
      return answer;
    }
    const double sent_s = ts->ts1 * 1e-9;
    if (last_request_s_ < 0 || std::abs(sent_s - last_request_s_) > 1e-6) return std::nullopt;
    const double rtt = arrival_s - sent_s;
    if (!(rtt >= 0 && rtt < kMaxRoundTripS)) return std::nullopt;
    const double offset = ts->tc1 * 1e-9 - 0.5 * (sent_s + arrival_s);
    stamped(ts->tc1 * 1e-9, arrival_s);
    sync_offset_s_ =
        sync_offset_s_ ? *sync_offset_s_ + kSyncGain * (offset - *sync_offset_s_) : offset;
  }
  return std::nullopt;
}

mavlink::Timesync MavlinkPoseTracker::timesync_request(double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  mavlink::Timesync t;
  t.ts1 = static_cast<std::int64_t>(now_s * 1e9);
  last_request_s_ = t.ts1 * 1e-9;
  return t;
}

std::optional<VehiclePose> MavlinkPoseTracker::pose_at_remote(double remote_s,
                                                              double local_s) const {
  if (positions_.empty() || attitudes_.empty()) return std::nullopt;
  double age = 0;
  struct Bracket {
    const Sample *a, *b;
    double w;  // weight of b
  };
  auto at = [&](const std::deque<Sample>& d) -> Bracket {
    if (remote_s >= d.back().t) {
      age = std::max(age, remote_s - d.back().t);
      return {&d.back(), &d.back(), 0};
    }
    if (remote_s <= d.front().t) return {&d.front(), &d.front(), 0};
    auto hi = std::upper_bound(d.begin(), d.end(), remote_s,
                               [](double t, const Sample& x) { return t < x.t; });
    const Sample& b = *hi;
    const Sample& a = *(hi - 1);
    return {&a, &b, b.t > a.t ? (remote_s - a.t) / (b.t - a.t) : 0};
  };
  const Bracket p = at(positions_);
  const Bracket q = at(attitudes_);
  VehiclePose v;
  const Eigen::Vector3d pos = (1 - p.w) * p.a->p + p.w * p.b->p;
  const Eigen::Quaterniond rot = q.a->q.slerp(q.w, q.b->q);
  v.body_to_ned.linear() = rot.toRotationMatrix();
  v.body_to_ned.translation() = pos;
  v.age_s = age;
  v.local_s = local_s;
  return v;
}

double MavlinkPoseTracker::offset_locked() const {
  if (sync_offset_s_) return *sync_offset_s_;
  double offset = arrivals_.front().second;
  for (const auto& a : arrivals_) offset = std::max(offset, a.second);
  return offset;
}

std::optional<VehiclePose> MavlinkPoseTracker::pose_at(double local_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (arrivals_.empty() && !sync_offset_s_) return std::nullopt;
  return pose_at_remote(local_s + offset_locked(), local_s);
}

std::optional<VehiclePose> MavlinkPoseTracker::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (positions_.empty() || attitudes_.empty()) return std::nullopt;
  const double newest = std::max(positions_.back().t, attitudes_.back().t);
  return pose_at_remote(newest, newest - offset_locked());
}

std::optional<std::uint64_t> MavlinkPoseTracker::remote_usec(double local_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (arrivals_.empty() && !sync_offset_s_) return std::nullopt;
  const double r = local_s + offset_locked();
  return r > 0 ? std::uint64_t(std::llround(r * 1e6)) : 0;
}

std::string MavlinkPoseTracker::time_source() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sync_offset_s_ ? "timesync" : arrivals_.empty() ? "none" : "arrival";
}

std::string MavlinkPoseTracker::attitude_source() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return attitude_from_ == AttitudeFrom::Quaternion ? "quaternion"
         : attitude_from_ == AttitudeFrom::Euler    ? "euler"
                                                    : "none";
}

std::uint64_t MavlinkPoseTracker::resets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return resets_;
}

}  // namespace uav
