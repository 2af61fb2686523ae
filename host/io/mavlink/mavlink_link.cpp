// MavlinkLink: sequence numbering and once-a-second HEARTBEAT pacing.
#include "uav/mavlink.hpp"

namespace uav {

MavlinkFrame MavlinkLink::encode_heartbeat(const mavlink::Heartbeat& hb) {
  return mavlink::encode_frame(mavlink::kMsgIdHeartbeat, mavlink::kCrcExtraHeartbeat,
                               mavlink::heartbeat_payload(hb), seq_++, sysid_, compid_);
}

MavlinkFrame MavlinkLink::encode_obstacle_distance(const ObstacleDistance& od) {
  return mavlink::encode_frame(mavlink::kMsgIdObstacleDistance, mavlink::kCrcExtraObstacleDistance,
                               mavlink::obstacle_distance_payload(od), seq_++, sysid_, compid_);
}

std::vector<MavlinkFrame> MavlinkLink::encode(const ObstacleDistance& od, double now_s) {
  std::vector<MavlinkFrame> frames;
  if (!sent_heartbeat_ || now_s - last_heartbeat_s_ >= 1.0 || now_s < last_heartbeat_s_) {
    frames.push_back(encode_heartbeat());
    sent_heartbeat_ = true;
    last_heartbeat_s_ = now_s;
  }
  frames.push_back(encode_obstacle_distance(od));
  return frames;
}

}  // namespace uav
