// MAVLink v2 payload serialisation (wire order, little-endian) and frame assembly.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <string>

#include "uav/error.hpp"
#include "uav/mavlink.hpp"
#include "uav/mavlink_receive.hpp"

namespace uav::mavlink {

namespace {
constexpr std::uint8_t kCheckInput[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
}  // namespace
static_assert(crc16_mcrf4xx(kCheckInput, sizeof kCheckInput) == 0x6F91,
              "CRC-16/MCRF4XX check value");
static_assert(crc_extra("OBSTACLE_DISTANCE", kObstacleDistanceBaseFields,
                        std::size(kObstacleDistanceBaseFields)) == kCrcExtraObstacleDistance,
              "OBSTACLE_DISTANCE CRC_EXTRA from its definition");
static_assert(crc_extra("HEARTBEAT", kHeartbeatBaseFields, std::size(kHeartbeatBaseFields)) ==
                  kCrcExtraHeartbeat,
              "HEARTBEAT CRC_EXTRA from its definition");

namespace {

/// Appends little-endian values to a payload.
class Writer {
 public:
  explicit Writer(std::size_t capacity) { bytes_.reserve(capacity); }
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void f32(float v) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    u32(bits);
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> bytes_;
};

}  // namespace

std::vector<std::uint8_t> heartbeat_payload(const Heartbeat& hb) {
  Writer w(kHeartbeatLength);
  w.u32(hb.custom_mode);
  w.u8(hb.type);
  w.u8(hb.autopilot);
  w.u8(hb.base_mode);
  w.u8(hb.system_status);
  w.u8(hb.mavlink_version);
  return w.take();
}

std::vector<std::uint8_t> obstacle_distance_payload(const ObstacleDistance& od) {
  Writer w(kObstacleDistanceLength);
  w.u64(od.time_usec);
  for (std::uint16_t d : od.distances_cm) w.u16(d);
  w.u16(od.min_distance_cm);
  w.u16(od.max_distance_cm);
  w.u8(od.sensor_type);
  const double inc = std::isfinite(od.increment_deg) ? std::round(od.increment_deg) : 1.0;
  w.u8(static_cast<std::uint8_t>(std::clamp(inc, 1.0, 255.0)));
  w.f32(od.increment_deg);
  w.f32(od.angle_offset_deg);
  w.u8(od.frame);
  return w.take();
}

std::vector<std::uint8_t> timesync_payload(const Timesync& t) {
  Writer w(kTimesyncLength);
  w.u64(static_cast<std::uint64_t>(t.tc1));
  w.u64(static_cast<std::uint64_t>(t.ts1));
  w.u8(t.target_system);
  w.u8(t.target_component);
  return w.take();
}

std::size_t truncated_length(const std::vector<std::uint8_t>& payload) {
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) --n;
  return n;
}

MavlinkFrame encode_frame(std::uint32_t msgid, std::uint8_t crc_extra,
                          const std::vector<std::uint8_t>& payload, std::uint8_t seq,
                          std::uint8_t sysid, std::uint8_t compid) {
  if (payload.empty() || payload.size() > 255)
    throw Error(ErrorCode::InvalidArgument, "mavlink encode_frame: payload length " +
                                                std::to_string(payload.size()) +
                                                " is outside 1..255");
  if (msgid > 0xFFFFFF)
    throw Error(ErrorCode::InvalidArgument,
                "mavlink encode_frame: msgid " + std::to_string(msgid) + " exceeds 24 bits");
  const std::size_t len = truncated_length(payload);
  MavlinkFrame f;
  f.reserve(kHeaderLength + len + kChecksumLength);
  f.push_back(kMagicV2);
  f.push_back(static_cast<std::uint8_t>(len));
  f.push_back(0);  // incompat_flags: unsigned
  f.push_back(0);  // compat_flags
  f.push_back(seq);
  f.push_back(sysid);
  f.push_back(compid);
  for (int i = 0; i < 3; ++i) f.push_back(static_cast<std::uint8_t>(msgid >> (8 * i)));
  f.insert(f.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len));
  std::uint16_t crc = crc16_mcrf4xx(f.data() + 1, f.size() - 1);
  crc = crc16_accumulate(crc_extra, crc);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

}  // namespace uav::mavlink
