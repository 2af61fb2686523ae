// Reading a --mavlink-file in tests: the OBSTACLE_DISTANCE messages it holds, through the
// library's parser (the frames' checksums are checked there).
#pragma once
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "uav/mavlink_receive.hpp"

namespace uav::testkit {

/// The fields of one OBSTACLE_DISTANCE the tests look at (payload offsets of common.xml).
struct FanMessage {
  std::uint64_t time_usec = 0;
  float increment_deg = 0, angle_offset_deg = 0;
  std::uint8_t frame = 0;
};

/// Every OBSTACLE_DISTANCE of the raw frames in `path`, in order.
inline std::vector<FanMessage> read_fan_messages(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  std::vector<FanMessage> out;
  MavlinkParser parser;
  parser.feed(bytes.data(), bytes.size(), [&](const mavlink::Message& m) {
    if (m.msgid != mavlink::kMsgIdObstacleDistance) return;
    FanMessage f;
    std::memcpy(&f.time_usec, m.payload.data(), 8);  // little-endian, as the hosts here
    std::memcpy(&f.increment_deg, m.payload.data() + 158, 4);
    std::memcpy(&f.angle_offset_deg, m.payload.data() + 162, 4);
    f.frame = m.payload[166];
    out.push_back(f);
  });
  return out;
}

}  // namespace uav::testkit
