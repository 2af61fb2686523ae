// MavlinkParser: v1/v2 frame splitting, CRC_EXTRA checks, resynchronisation after bad bytes.
#include <algorithm>
#include <cstring>
#include <iterator>

#include "uav/mavlink_receive.hpp"

namespace uav {

namespace mavlink {

static_assert(crc_extra("SYSTEM_TIME", kSystemTimeBaseFields, std::size(kSystemTimeBaseFields)) ==
                  kCrcExtraSystemTime,
              "SYSTEM_TIME CRC_EXTRA from its definition");
static_assert(crc_extra("ATTITUDE", kAttitudeBaseFields, std::size(kAttitudeBaseFields)) ==
                  kCrcExtraAttitude,
              "ATTITUDE CRC_EXTRA from its definition");
static_assert(crc_extra("ATTITUDE_QUATERNION", kAttitudeQuaternionBaseFields,
                        std::size(kAttitudeQuaternionBaseFields)) == kCrcExtraAttitudeQuaternion,
              "ATTITUDE_QUATERNION CRC_EXTRA from its definition");
static_assert(crc_extra("LOCAL_POSITION_NED", kLocalPositionNedBaseFields,
                        std::size(kLocalPositionNedBaseFields)) == kCrcExtraLocalPositionNed,
              "LOCAL_POSITION_NED CRC_EXTRA from its definition");
static_assert(crc_extra("TIMESYNC", kTimesyncBaseFields, std::size(kTimesyncBaseFields)) ==
                  kCrcExtraTimesync,
              "TIMESYNC CRC_EXTRA from its definition");
static_assert(crc_extra("ODOMETRY", kOdometryBaseFields, std::size(kOdometryBaseFields)) ==
                  kCrcExtraOdometry,
              "ODOMETRY CRC_EXTRA from its definition");

const MessageInfo* message_info(std::uint32_t msgid) {
  static constexpr MessageInfo kKnown[] = {
      {kMsgIdHeartbeat, kCrcExtraHeartbeat, kHeartbeatLength},
      {kMsgIdSystemTime, kCrcExtraSystemTime, 12},
      {kMsgIdAttitude, kCrcExtraAttitude, 28},
      {kMsgIdAttitudeQuaternion, kCrcExtraAttitudeQuaternion, 48},
      {kMsgIdLocalPositionNed, kCrcExtraLocalPositionNed, 28},
      {kMsgIdTimesync, kCrcExtraTimesync, kTimesyncLength},
      {kMsgIdObstacleDistance, kCrcExtraObstacleDistance, kObstacleDistanceLength},
      {kMsgIdOdometry, kCrcExtraOdometry, 233},
  };
  for (const MessageInfo& m : kKnown)
    if (m.msgid == msgid) return &m;
  return nullptr;
}

}  // namespace mavlink

namespace {
constexpr std::size_t kV1Header = 6, kV2Header = 10;
}  // namespace

std::size_t MavlinkParser::try_frame(const Handler& on_message) {
  const bool v2 = buf_[0] == mavlink::kMagicV2;
  const std::size_t header = v2 ? kV2Header : kV1Header;
  if (buf_.size() < header) return 0;
  const std::size_t len = buf_[1];
  std::size_t total = header + len + mavlink::kChecksumLength;
  if (v2) {
    if (buf_[2] & ~mavlink::kIflagSigned) {  // an incompatibility this parser cannot handle
      ++stats_.garbage_bytes;
      return 1;
    }
    if (buf_[2] & mavlink::kIflagSigned) total += mavlink::kSignatureLength;
  }
  if (buf_.size() < total) return 0;
  mavlink::Message m;
  m.v2 = v2;
  m.length = static_cast<std::uint8_t>(len);
  m.seq = buf_[v2 ? 4 : 2];
  m.sysid = buf_[v2 ? 5 : 3];
  m.compid = buf_[v2 ? 6 : 4];
  m.msgid = v2 ? std::uint32_t(buf_[7]) | std::uint32_t(buf_[8]) << 8 | std::uint32_t(buf_[9]) << 16
               : buf_[5];
  const mavlink::MessageInfo* info = mavlink::message_info(m.msgid);
  if (!info) {
    ++stats_.unknown;
    return total;
  }
  std::uint16_t crc = mavlink::crc16_mcrf4xx(buf_.data() + 1, header + len - 1);
  crc = mavlink::crc16_accumulate(info->crc_extra, crc);
  const std::size_t at = header + len;
  const std::uint16_t wire = static_cast<std::uint16_t>(buf_[at] | buf_[at + 1] << 8);
  if (crc != wire || len > info->length) {
    ++stats_.crc_errors;
    return 1;
  }
  std::memcpy(m.payload.data(), buf_.data() + header, len);
  ++stats_.received;
  on_message(m);
  return total;
}

void MavlinkParser::feed(const std::uint8_t* data, std::size_t n, const Handler& on_message) {
  buf_.insert(buf_.end(), data, data + n);
  std::size_t start = 0;
  while (start < buf_.size()) {
    const auto magic = std::find_if(
        buf_.begin() + std::ptrdiff_t(start), buf_.end(),
        [](std::uint8_t b) { return b == mavlink::kMagicV2 || b == mavlink::kMagicV1; });
    const std::size_t at = std::size_t(magic - buf_.begin());
    stats_.garbage_bytes += at - start;
    buf_.erase(buf_.begin(), magic);
    if (buf_.empty()) return;
    const std::size_t used = try_frame(on_message);
    if (used == 0) return;  // an incomplete frame: wait for more bytes
    start = used;
  }
  buf_.clear();
}

void MavlinkParser::end_of_datagram() {
  if (!buf_.empty()) ++stats_.truncated;
  buf_.clear();
}

}  // namespace uav
