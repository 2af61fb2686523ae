// Fuzz harness: the MAVLink receiver on arbitrary bytes - the parser fed in chunks (the first
// byte picks the chunk size, so stream and datagram splits are both explored), every accepted
// message through every decoder and the pose tracker.
#include <uav/error.hpp>
#include <uav/mavlink_pose.hpp>
#include <uav/mavlink_receive.hpp>

#include "harnesses.hpp"

namespace uav::fuzz {

void fuzz_mavlink(const uint8_t* data, size_t size) {
  if (size == 0) return;
  const size_t chunk = 1 + data[0] % 64;
  const bool datagrams = data[0] & 0x80;
  MavlinkParser parser;
  MavlinkPoseTracker tracker;
  double t = 0;
  const MavlinkParser::Handler handle = [&](const mavlink::Message& m) {
    mavlink::decode_heartbeat(m);
    mavlink::decode_attitude(m);
    mavlink::decode_attitude_quaternion(m);
    mavlink::decode_local_position_ned(m);
    mavlink::decode_odometry(m);
    mavlink::decode_timesync(m);
    mavlink::decode_system_time(m);
    tracker.on_message(m, t);
    t += 0.01;
    tracker.pose_at(t);
    tracker.remote_usec(t);
    tracker.attitude_source();
  };
  for (size_t at = 1; at < size; at += chunk) {
    parser.feed(data + at, std::min(chunk, size - at), handle);
    if (datagrams) parser.end_of_datagram();
  }
  const MavlinkParserStats& s = parser.stats();
  if (s.received + s.crc_errors + s.truncated + s.unknown > size) __builtin_trap();
}

}  // namespace uav::fuzz
