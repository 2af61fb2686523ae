// Decoders of the received messages: little-endian fields at their wire offsets.
#include <cstring>

#include "uav/mavlink_receive.hpp"

namespace uav::mavlink {

namespace {

/// Reads little-endian values from a zero-padded payload.
class Reader {
 public:
  explicit Reader(const Message& m) : p_(m.payload.data()) {}
  std::uint8_t u8(std::size_t at) const { return p_[at]; }
  std::uint32_t u32(std::size_t at) const { return std::uint32_t(le(at, 4)); }
  std::uint64_t u64(std::size_t at) const { return le(at, 8); }
  std::int64_t i64(std::size_t at) const { return static_cast<std::int64_t>(le(at, 8)); }
  float f32(std::size_t at) const {
    const std::uint32_t bits = u32(at);
    float v = 0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

 private:
  std::uint64_t le(std::size_t at, int n) const {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(p_[at + std::size_t(i)]) << (8 * i);
    return v;
  }
  const std::uint8_t* p_;
};

}  // namespace

std::optional<Heartbeat> decode_heartbeat(const Message& m) {
  if (m.msgid != kMsgIdHeartbeat) return std::nullopt;
  const Reader r(m);
  Heartbeat h;
  h.custom_mode = r.u32(0);
  h.type = r.u8(4);
  h.autopilot = r.u8(5);
  h.base_mode = r.u8(6);
  h.system_status = r.u8(7);
  h.mavlink_version = r.u8(8);
  return h;
}

std::optional<Attitude> decode_attitude(const Message& m) {
  if (m.msgid != kMsgIdAttitude) return std::nullopt;
  const Reader r(m);
  Attitude a;
  a.time_boot_ms = r.u32(0);
  a.roll = r.f32(4);
  a.pitch = r.f32(8);
  a.yaw = r.f32(12);
  for (int i = 0; i < 3; ++i) a.rates[i] = r.f32(16 + 4 * std::size_t(i));
  return a;
}

std::optional<AttitudeQuaternion> decode_attitude_quaternion(const Message& m) {
  if (m.msgid != kMsgIdAttitudeQuaternion) return std::nullopt;
  const Reader r(m);
  AttitudeQuaternion a;
  a.time_boot_ms = r.u32(0);
  for (int i = 0; i < 4; ++i) a.q[i] = r.f32(4 + 4 * std::size_t(i));
  for (int i = 0; i < 3; ++i) a.rates[i] = r.f32(20 + 4 * std::size_t(i));
  return a;
}

std::optional<LocalPositionNed> decode_local_position_ned(const Message& m) {
  if (m.msgid != kMsgIdLocalPositionNed) return std::nullopt;
  const Reader r(m);
  LocalPositionNed p;
  p.time_boot_ms = r.u32(0);
  p.x = r.f32(4);
  p.y = r.f32(8);
  p.z = r.f32(12);
  p.vx = r.f32(16);
  p.vy = r.f32(20);
  p.vz = r.f32(24);
  return p;
}

std::optional<Odometry> decode_odometry(const Message& m) {
  if (m.msgid != kMsgIdOdometry) return std::nullopt;
  const Reader r(m);
  Odometry o;
  o.time_usec = r.u64(0);
  o.x = r.f32(8);
  o.y = r.f32(12);
  o.z = r.f32(16);
  for (int i = 0; i < 4; ++i) o.q[i] = r.f32(20 + 4 * std::size_t(i));
  for (int i = 0; i < 3; ++i) o.v[i] = r.f32(36 + 4 * std::size_t(i));
  o.frame_id = r.u8(228);
  o.child_frame_id = r.u8(229);
  return o;
}

std::optional<Timesync> decode_timesync(const Message& m) {
  if (m.msgid != kMsgIdTimesync) return std::nullopt;
  const Reader r(m);
  Timesync t;
  t.tc1 = r.i64(0);
  t.ts1 = r.i64(8);
  t.target_system = r.u8(16);
  t.target_component = r.u8(17);
  return t;
}

std::optional<SystemTime> decode_system_time(const Message& m) {
  if (m.msgid != kMsgIdSystemTime) return std::nullopt;
  const Reader r(m);
  SystemTime s;
  s.time_unix_usec = r.u64(0);
  s.time_boot_ms = r.u32(8);
  return s;
}

}  // namespace uav::mavlink
