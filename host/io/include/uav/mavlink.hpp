// MAVLink v2 encoder for OBSTACLE_DISTANCE and HEARTBEAT (no MAVLink library needed).
//
// Frame (MAVLink 2, unsigned), all multi-byte values little-endian:
//
//   offset  size  field
//   0       1     magic 0xFD
//   1       1     payload length L (after truncation, see below)
//   2       1     incompat_flags = 0 (not signed)
//   3       1     compat_flags = 0
//   4       1     sequence (per link, 0..255 then wraps to 0)
//   5       1     system id
//   6       1     component id
//   7       3     message id, 24 bits
//   10      L     payload
//   10+L    2     checksum: CRC-16/MCRF4XX over bytes 1 .. 9+L, then the message's CRC_EXTRA
//
// Payload: the fields in MAVLink wire order: the base (non-extension) fields stably sorted
// by the size of their element type, largest first (an array sorts by its element type),
// then the extension fields in definition order. Trailing zero bytes of the payload are
// removed before sending (MAVLink 2 truncation), keeping at least one byte; the receiver
// pads with zeros.
//
// CRC-16/MCRF4XX (the X.25 CRC used by MAVLink): poly 0x1021 reflected (0x8408), init
// 0xFFFF, no final xor; CRC("123456789") = 0x6F91. Per byte b:
//   t = b ^ (crc & 0xFF);  t ^= (t << 4) & 0xFF;
//   crc = (crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)
//
// CRC_EXTRA: the CRC of "NAME " followed, for each base field in wire order, by "type "
// and "name " (type without array suffix; uint8_t_mavlink_version counts as uint8_t) and,
// for arrays, one byte holding the array length; CRC_EXTRA = (crc & 0xFF) ^ (crc >> 8).
// Extension fields do not enter it.
//
// Definitions (github.com/mavlink/mavlink, message_definitions/v1.0):
//
// OBSTACLE_DISTANCE, id 330, common.xml; CRC_EXTRA 23; length 167 (158 without extensions).
//   definition order: time_usec uint64_t, sensor_type uint8_t, distances uint16_t[72],
//   increment uint8_t, min_distance uint16_t, max_distance uint16_t, <extensions>,
//   increment_f float, angle_offset float, frame uint8_t.
//   wire layout:  0 time_usec u64 (us) | 8 distances u16[72] (cm) | 152 min_distance u16
//   (cm) | 154 max_distance u16 (cm) | 156 sensor_type u8 (MAV_DISTANCE_SENSOR) | 157
//   increment u8 (deg) | 158 increment_f float (deg) | 162 angle_offset float (deg) | 166
//   frame u8 (MAV_FRAME).
// HEARTBEAT, id 0, minimal.xml; CRC_EXTRA 50; length 9.
//   definition order: type uint8_t, autopilot uint8_t, base_mode uint8_t, custom_mode
//   uint32_t, system_status uint8_t, mavlink_version uint8_t_mavlink_version.
//   wire layout:  0 custom_mode u32 | 4 type | 5 autopilot | 6 base_mode | 7 system_status |
//   8 mavlink_version.
// Both CRC_EXTRA values are computed from these tables at compile time (static_assert in
// host/mavlink/mavlink_messages.cpp) and equal the published ones: the mavgen C headers
// (MAVLINK_MSG_ID_OBSTACLE_DISTANCE_CRC 23, HEARTBEAT 50 in MAVLINK_MESSAGE_CRCS) and
// mavlink-mappings' MSG_ID_MAGIC_NUMBER (330 -> 23, 0 -> 50), which node-mavlink checks.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "uav/obstacle_distance.hpp"

namespace uav {

/// One encoded MAVLink v2 frame (header, payload, checksum), ready to send.
using MavlinkFrame = std::vector<std::uint8_t>;

namespace mavlink {

constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::size_t kHeaderLength = 10;
constexpr std::size_t kChecksumLength = 2;

constexpr std::uint32_t kMsgIdHeartbeat = 0;
constexpr std::uint32_t kMsgIdObstacleDistance = 330;
constexpr std::uint8_t kCrcExtraHeartbeat = 50;
constexpr std::uint8_t kCrcExtraObstacleDistance = 23;
constexpr std::size_t kHeartbeatLength = 9;
constexpr std::size_t kObstacleDistanceLength = 167;

constexpr std::uint8_t kMavTypeOnboardController = 18;  ///< MAV_TYPE_ONBOARD_CONTROLLER
constexpr std::uint8_t kMavAutopilotInvalid = 8;        ///< MAV_AUTOPILOT_INVALID
constexpr std::uint8_t kMavStateActive = 4;             ///< MAV_STATE_ACTIVE
constexpr std::uint8_t kMavlinkVersion = 3;             ///< common.xml / minimal.xml <version>
constexpr std::uint8_t kCompIdObstacleAvoidance = 196;  ///< MAV_COMP_ID_OBSTACLE_AVOIDANCE
constexpr std::uint8_t kDefaultSystemId = 1;

/// One field of a message definition, as it enters CRC_EXTRA.
struct FieldDef {
  const char* type;           ///< C type without array suffix, e.g. "uint16_t"
  const char* name;           ///< field name
  std::uint8_t array_length;  ///< 0 for a scalar
};

/// OBSTACLE_DISTANCE base fields in wire order.
inline constexpr FieldDef kObstacleDistanceBaseFields[] = {
    {"uint64_t", "time_usec", 0},    {"uint16_t", "distances", 72}, {"uint16_t", "min_distance", 0},
    {"uint16_t", "max_distance", 0}, {"uint8_t", "sensor_type", 0}, {"uint8_t", "increment", 0},
};
/// HEARTBEAT base fields in wire order (mavlink_version's magic type counts as uint8_t).
inline constexpr FieldDef kHeartbeatBaseFields[] = {
    {"uint32_t", "custom_mode", 0},  {"uint8_t", "type", 0},
    {"uint8_t", "autopilot", 0},     {"uint8_t", "base_mode", 0},
    {"uint8_t", "system_status", 0}, {"uint8_t", "mavlink_version", 0},
};

/// CRC-16/MCRF4XX of one more byte.
constexpr std::uint16_t crc16_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t t = static_cast<std::uint8_t>(byte ^ (crc & 0xFF));
  t = static_cast<std::uint8_t>(t ^ (t << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
}

/// CRC-16/MCRF4XX of `n` bytes, continuing from `crc` (0xFFFF to start).
constexpr std::uint16_t crc16_mcrf4xx(const std::uint8_t* data, std::size_t n,
                                      std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < n; ++i) crc = crc16_accumulate(data[i], crc);
  return crc;
}

/// CRC_EXTRA of a message from its name and its base fields in wire order.
constexpr std::uint8_t crc_extra(const char* message_name, const FieldDef* fields,
                                 std::size_t count) {
  std::uint16_t crc = 0xFFFF;
  auto add_word = [&crc](const char* s) {
    for (; *s; ++s) crc = crc16_accumulate(static_cast<std::uint8_t>(*s), crc);
    crc = crc16_accumulate(' ', crc);
  };
  add_word(message_name);
  for (std::size_t i = 0; i < count; ++i) {
    add_word(fields[i].type);
    add_word(fields[i].name);
    if (fields[i].array_length) crc = crc16_accumulate(fields[i].array_length, crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

/// HEARTBEAT contents; the defaults describe uavision: an onboard controller, no autopilot,
/// active.
struct Heartbeat {
  std::uint8_t type = kMavTypeOnboardController;
  std::uint8_t autopilot = kMavAutopilotInvalid;
  std::uint8_t base_mode = 0;
  std::uint32_t custom_mode = 0;
  std::uint8_t system_status = kMavStateActive;
  std::uint8_t mavlink_version = kMavlinkVersion;
};

/// The 9-byte HEARTBEAT payload in wire order (not truncated).
std::vector<std::uint8_t> heartbeat_payload(const Heartbeat& hb);

/// The 167-byte OBSTACLE_DISTANCE payload in wire order (not truncated). `increment` (uint8)
/// is increment_deg rounded, clamped to 1..255, for receivers that ignore increment_f;
/// increment_f, angle_offset and frame are sent as they are.
std::vector<std::uint8_t> obstacle_distance_payload(const ObstacleDistance& od);

/// Payload length after MAVLink 2 trailing-zero truncation (at least 1).
std::size_t truncated_length(const std::vector<std::uint8_t>& payload);

/// A complete frame: header (magic, truncated length, flags 0, seq, ids, 24-bit msgid), the
/// truncated payload and the checksum with `crc_extra`. Throws Error{InvalidArgument} for an
/// empty payload, one longer than 255 bytes or a msgid above 2^24 - 1.
MavlinkFrame encode_frame(std::uint32_t msgid, std::uint8_t crc_extra,
                          const std::vector<std::uint8_t>& payload, std::uint8_t seq,
                          std::uint8_t sysid, std::uint8_t compid);

}  // namespace mavlink

/// One MAVLink link: system/component ids and the sequence counter, which every frame
/// encoded through it advances (255 wraps to 0). Also paces the HEARTBEAT: encode() puts one
/// before the message when none was sent yet or at least 1 s has passed since the last one
/// (time is passed in, so it can be tested; a clock that goes backwards restarts the pacing).
class MavlinkLink {
 public:
  explicit MavlinkLink(std::uint8_t sysid = mavlink::kDefaultSystemId,
                       std::uint8_t compid = mavlink::kCompIdObstacleAvoidance)
      : sysid_(sysid), compid_(compid) {}

  /// Frames to send at time `now_s` (seconds, any monotonic origin): [HEARTBEAT,]
  /// OBSTACLE_DISTANCE. Send each frame as it is (one UDP datagram per frame).
  std::vector<MavlinkFrame> encode(const ObstacleDistance& od, double now_s);

  /// A HEARTBEAT frame now (does not touch the pacing).
  MavlinkFrame encode_heartbeat(const mavlink::Heartbeat& hb = {});
  /// An OBSTACLE_DISTANCE frame.
  MavlinkFrame encode_obstacle_distance(const ObstacleDistance& od);

  std::uint8_t sysid() const { return sysid_; }
  std::uint8_t compid() const { return compid_; }
  /// Sequence number the next frame will carry.
  std::uint8_t next_seq() const { return seq_; }
  void set_next_seq(std::uint8_t seq) { seq_ = seq; }

 private:
  std::uint8_t sysid_, compid_;
  std::uint8_t seq_ = 0;
  bool sent_heartbeat_ = false;
  double last_heartbeat_s_ = 0;
};

}  // namespace uav
