// MAVLink receiver: a v1 + v2 frame parser (CRC checked with CRC_EXTRA, bad and truncated
// frames counted and skipped) and decoders of the messages uavision reads from an autopilot.
//
// Frames (all values little-endian):
//   v1: 0xFE | len | seq | sysid | compid | msgid (8 bit) | payload[len] | crc16
//   v2: 0xFD | len | incompat | compat | seq | sysid | compid | msgid (24 bit) | payload[len]
//       | crc16 | signature[13] when incompat bit 0 (MAVLINK_IFLAG_SIGNED) is set
// The checksum is CRC-16/MCRF4XX over the bytes after the magic up to the end of the payload,
// then the message's CRC_EXTRA (see mavlink.hpp). A v2 payload may be truncated (trailing
// zeros removed); the receiver pads it with zeros to the message's full length. Signatures are
// skipped, not verified.
//
// Definitions (github.com/mavlink/mavlink message_definitions/v1.0, common.xml unless noted),
// base fields in wire order (largest type first, stable), extensions after "|":
//   ATTITUDE 30, CRC_EXTRA 39: time_boot_ms u32 (ms), roll pitch yaw float (rad, body FRD to
//     local NED as R = Rz(yaw) Ry(pitch) Rx(roll), the aeronautical ZYX order), rollspeed
//     pitchspeed yawspeed float (rad/s). Length 28. (ArduPilot's SR*_EXTRA1 stream.)
//   ATTITUDE_QUATERNION 31, CRC_EXTRA 246: time_boot_ms u32 (ms), q1 q2 q3 q4 float (w x y z,
//     body FRD to local NED), rollspeed pitchspeed yawspeed float (rad/s) | repr_offset_q
//     float[4]. Length 32 (48).
//   LOCAL_POSITION_NED 32, CRC_EXTRA 185: time_boot_ms u32, x y z vx vy vz float (m, m/s,
//     local NED). Length 28.
//   ODOMETRY 331, CRC_EXTRA 91: time_usec u64, x y z float, q float[4] (w x y z), vx vy vz
//     rollspeed pitchspeed yawspeed float, pose_covariance float[21], velocity_covariance
//     float[21], frame_id u8 (MAV_FRAME), child_frame_id u8 | reset_counter u8,
//     estimator_type u8, quality int8. Length 230 (233).
//   TIMESYNC 111, CRC_EXTRA 34: tc1 int64 (ns), ts1 int64 (ns) | target_system u8,
//     target_component u8. Length 16 (18).
//   SYSTEM_TIME 2, CRC_EXTRA 137: time_unix_usec u64, time_boot_ms u32. Length 12.
//   HEARTBEAT 0 (minimal.xml) and OBSTACLE_DISTANCE 330: see mavlink.hpp.
// The CRC_EXTRA values are computed from these tables at compile time (static_assert in
// host/mavlink/mavlink_parser.cpp) and equal the mavgen headers' MAVLINK_MESSAGE_CRCS and
// mavlink-mappings' MSG_ID_MAGIC_NUMBER.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "uav/mavlink.hpp"

namespace uav {
namespace mavlink {

constexpr std::uint8_t kMagicV1 = 0xFE;
constexpr std::uint8_t kIflagSigned = 0x01;
constexpr std::size_t kSignatureLength = 13;

constexpr std::uint32_t kMsgIdSystemTime = 2;
constexpr std::uint32_t kMsgIdAttitude = 30;
constexpr std::uint32_t kMsgIdAttitudeQuaternion = 31;
constexpr std::uint32_t kMsgIdLocalPositionNed = 32;
constexpr std::uint32_t kMsgIdTimesync = 111;
constexpr std::uint32_t kMsgIdOdometry = 331;
constexpr std::uint8_t kCrcExtraSystemTime = 137;
constexpr std::uint8_t kCrcExtraAttitude = 39;
constexpr std::uint8_t kCrcExtraAttitudeQuaternion = 246;
constexpr std::uint8_t kCrcExtraLocalPositionNed = 185;
constexpr std::uint8_t kCrcExtraTimesync = 34;
constexpr std::uint8_t kCrcExtraOdometry = 91;
constexpr std::size_t kTimesyncLength = 18;

inline constexpr FieldDef kSystemTimeBaseFields[] = {{"uint64_t", "time_unix_usec", 0},
                                                     {"uint32_t", "time_boot_ms", 0}};
inline constexpr FieldDef kAttitudeBaseFields[] = {
    {"uint32_t", "time_boot_ms", 0}, {"float", "roll", 0},
    {"float", "pitch", 0},           {"float", "yaw", 0},
    {"float", "rollspeed", 0},       {"float", "pitchspeed", 0},
    {"float", "yawspeed", 0}};
inline constexpr FieldDef kAttitudeQuaternionBaseFields[] = {{"uint32_t", "time_boot_ms", 0},
                                                             {"float", "q1", 0},
                                                             {"float", "q2", 0},
                                                             {"float", "q3", 0},
                                                             {"float", "q4", 0},
                                                             {"float", "rollspeed", 0},
                                                             {"float", "pitchspeed", 0},
                                                             {"float", "yawspeed", 0}};
inline constexpr FieldDef kLocalPositionNedBaseFields[] = {{"uint32_t", "time_boot_ms", 0},
                                                           {"float", "x", 0},
                                                           {"float", "y", 0},
                                                           {"float", "z", 0},
                                                           {"float", "vx", 0},
                                                           {"float", "vy", 0},
                                                           {"float", "vz", 0}};
inline constexpr FieldDef kTimesyncBaseFields[] = {{"int64_t", "tc1", 0}, {"int64_t", "ts1", 0}};
inline constexpr FieldDef kOdometryBaseFields[] = {{"uint64_t", "time_usec", 0},
                                                   {"float", "x", 0},
                                                   {"float", "y", 0},
                                                   {"float", "z", 0},
                                                   {"float", "q", 4},
                                                   {"float", "vx", 0},
                                                   {"float", "vy", 0},
                                                   {"float", "vz", 0},
                                                   {"float", "rollspeed", 0},
                                                   {"float", "pitchspeed", 0},
                                                   {"float", "yawspeed", 0},
                                                   {"float", "pose_covariance", 21},
                                                   {"float", "velocity_covariance", 21},
                                                   {"uint8_t", "frame_id", 0},
                                                   {"uint8_t", "child_frame_id", 0}};

/// What the parser knows of a message id: CRC_EXTRA and the payload length with extensions.
struct MessageInfo {
  std::uint32_t msgid;
  std::uint8_t crc_extra;
  std::uint8_t length;
};
/// The messages the parser checks and accepts; nullptr for others.
const MessageInfo* message_info(std::uint32_t msgid);

/// One frame that passed its checksum. `payload` is zero-padded to the full length.
struct Message {
  std::uint32_t msgid = 0;
  std::uint8_t sysid = 0, compid = 0, seq = 0;
  bool v2 = true;
  std::uint8_t length = 0;  ///< payload bytes on the wire (before padding)
  std::array<std::uint8_t, 255> payload{};
};

struct Attitude {
  std::uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0;  ///< radians, ZYX (see the table above)
  float rates[3] = {0, 0, 0};          ///< rollspeed pitchspeed yawspeed, rad/s
};
struct AttitudeQuaternion {
  std::uint32_t time_boot_ms = 0;
  float q[4] = {1, 0, 0, 0};  ///< w x y z, body FRD to local NED
  float rates[3] = {0, 0, 0};
};
struct LocalPositionNed {
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;
};
struct Odometry {
  std::uint64_t time_usec = 0;
  std::uint8_t frame_id = 0, child_frame_id = 0;
  float x = 0, y = 0, z = 0;
  float q[4] = {1, 0, 0, 0};
  float v[3] = {0, 0, 0};
};
struct Timesync {
  std::int64_t tc1 = 0, ts1 = 0;
  std::uint8_t target_system = 0, target_component = 0;
};
struct SystemTime {
  std::uint64_t time_unix_usec = 0;
  std::uint32_t time_boot_ms = 0;
};

/// Decoders: nullopt when `m` is another message.
std::optional<Heartbeat> decode_heartbeat(const Message& m);
std::optional<Attitude> decode_attitude(const Message& m);
std::optional<AttitudeQuaternion> decode_attitude_quaternion(const Message& m);
std::optional<LocalPositionNed> decode_local_position_ned(const Message& m);
std::optional<Odometry> decode_odometry(const Message& m);
std::optional<Timesync> decode_timesync(const Message& m);
std::optional<SystemTime> decode_system_time(const Message& m);

/// The 18-byte TIMESYNC payload in wire order (not truncated).
std::vector<std::uint8_t> timesync_payload(const Timesync& t);

}  // namespace mavlink

/// What a parser saw.
struct MavlinkParserStats {
  std::uint64_t received = 0;       ///< frames accepted (checksum correct)
  std::uint64_t crc_errors = 0;     ///< frames of a known message whose checksum was wrong
  std::uint64_t truncated = 0;      ///< frames cut off by the end of a datagram
  std::uint64_t unknown = 0;        ///< well-formed frames of messages the parser does not know
  std::uint64_t garbage_bytes = 0;  ///< bytes skipped outside any frame
};

/// Splits a byte stream (serial) or datagrams (UDP) into checked MAVLink frames.
/// A frame of a known message with a wrong checksum is counted and only its first byte is
/// dropped, so that a frame starting inside it is still found; a frame of an unknown message
/// is skipped whole (its checksum cannot be checked). Single-threaded object.
class MavlinkParser {
 public:
  using Handler = std::function<void(const mavlink::Message&)>;

  /// Parses `n` more bytes, calling `on_message` for each accepted frame, in order.
  void feed(const std::uint8_t* data, std::size_t n, const Handler& on_message);
  /// A datagram ended: an incomplete frame left over counts as truncated and is dropped.
  void end_of_datagram();
  const MavlinkParserStats& stats() const { return stats_; }

 private:
  /// Tries the frame at buf_[0] (a magic byte): 0 = need more bytes, else bytes consumed.
  std::size_t try_frame(const Handler& on_message);

  std::vector<std::uint8_t> buf_;
  MavlinkParserStats stats_;
};

}  // namespace uav
