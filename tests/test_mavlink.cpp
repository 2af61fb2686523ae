// MAVLink v2 encoder: CRC, CRC_EXTRA, payload layout, truncation, frames byte by byte,
// sequence wrap, heartbeat pacing, file and UDP sinks.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "support/cli_runner.hpp"
#include "uav/error.hpp"
#include "uav/mavlink.hpp"
#include "uav/mavlink_sink.hpp"

namespace uav {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// Bit-by-bit reflected CRC-16 (poly 0x8408), an implementation independent of the
/// library's byte-wise formula.
std::uint16_t crc_bitwise(const Bytes& data, std::uint16_t crc = 0xFFFF) {
  for (std::uint8_t b : data) {
    crc ^= b;
    for (int i = 0; i < 8; ++i)
      crc = (crc & 1) ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408)
                      : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

Bytes from_hex(const std::string& hex) {
  Bytes b;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    b.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return b;
}

ObstacleDistance sample_fan() {
  ObstacleDistance od;
  od.time_usec = 123456789;
  for (int i = 0; i < 60; ++i) od.distances_cm[i] = static_cast<std::uint16_t>(100 + i);
  od.min_distance_cm = 20;
  od.max_distance_cm = 1000;
  od.increment_deg = 1.25f;
  od.angle_offset_deg = -44.375f;
  return od;
}

TEST(MavlinkCrc, KnownCheckValue) {
  const Bytes check = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(mavlink::crc16_mcrf4xx(check.data(), check.size()), 0x6F91);
  EXPECT_EQ(crc_bitwise(check), 0x6F91);
  Bytes noise(300);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>(i * 37 + 11);
  EXPECT_EQ(mavlink::crc16_mcrf4xx(noise.data(), noise.size()), crc_bitwise(noise));
}

TEST(MavlinkCrc, CrcExtraFromTheDefinitionsMatchesThePublishedValues) {
  using namespace mavlink;
  EXPECT_EQ(crc_extra("OBSTACLE_DISTANCE", kObstacleDistanceBaseFields,
                      std::size(kObstacleDistanceBaseFields)),
            23);
  EXPECT_EQ(crc_extra("HEARTBEAT", kHeartbeatBaseFields, std::size(kHeartbeatBaseFields)), 50);
  EXPECT_EQ(kCrcExtraObstacleDistance, 23);
  EXPECT_EQ(kCrcExtraHeartbeat, 50);
  // Definition order instead of wire order gives another value: the order matters.
  const FieldDef definition_order[] = {
      {"uint64_t", "time_usec", 0},    {"uint8_t", "sensor_type", 0},
      {"uint16_t", "distances", 72},   {"uint8_t", "increment", 0},
      {"uint16_t", "min_distance", 0}, {"uint16_t", "max_distance", 0}};
  EXPECT_NE(crc_extra("OBSTACLE_DISTANCE", definition_order, 6), 23);
}

TEST(MavlinkFrame, ObstacleDistancePayloadLayout) {
  ObstacleDistance od = sample_fan();
  od.distances_cm[71] = 0xBEEF;
  od.sensor_type = 4;
  const Bytes p = mavlink::obstacle_distance_payload(od);
  ASSERT_EQ(p.size(), 167u);
  std::uint64_t t = 0;
  for (int i = 0; i < 8; ++i) t |= std::uint64_t(p[i]) << (8 * i);
  EXPECT_EQ(t, 123456789u);
  EXPECT_EQ(p[8] | p[9] << 8, 100);                       // distances[0]
  EXPECT_EQ(p[8 + 2 * 71] | p[9 + 2 * 71] << 8, 0xBEEF);  // distances[71]
  EXPECT_EQ(p[152] | p[153] << 8, 20);                    // min_distance
  EXPECT_EQ(p[154] | p[155] << 8, 1000);                  // max_distance
  EXPECT_EQ(p[156], 4);                                   // sensor_type
  EXPECT_EQ(p[157], 1);                                   // increment (uint8, rounded)
  float f = 0;
  std::memcpy(&f, &p[158], 4);  // little-endian host
  EXPECT_EQ(f, 1.25f);          // increment_f
  std::memcpy(&f, &p[162], 4);
  EXPECT_EQ(f, -44.375f);  // angle_offset
  EXPECT_EQ(p[166], 12);   // frame = MAV_FRAME_BODY_FRD
}

TEST(MavlinkFrame, HeartbeatByteByByte) {
  MavlinkLink link(1, 196);
  const Bytes frame = link.encode_heartbeat();
  // Reference: node-mavlink 2.3.0 MavLinkProtocolV2(1, 196).serialize(Heartbeat{18, 8, 0, 0,
  // 4, 3}, seq 0).
  EXPECT_EQ(frame, from_hex("fd0900000001c4000000000000001208000403f49a"));
  // And field by field.
  const Bytes header = {0xFD, 9, 0, 0, 0, 1, 196, 0, 0, 0};
  const Bytes payload = {0, 0, 0, 0, 18, 8, 0, 4, 3};
  Bytes body(header.begin() + 1, header.end());
  body.insert(body.end(), payload.begin(), payload.end());
  body.push_back(50);  // CRC_EXTRA
  const std::uint16_t crc = crc_bitwise(body);
  Bytes expected = header;
  expected.insert(expected.end(), payload.begin(), payload.end());
  expected.push_back(crc & 0xFF);
  expected.push_back(crc >> 8);
  EXPECT_EQ(frame, expected);
}

TEST(MavlinkFrame, ObstacleDistanceMatchesNodeMavlinkReference) {
  MavlinkLink link(7, 196);
  link.set_next_seq(42);
  ObstacleDistance od = sample_fan();
  od.sensor_type = 4;
  const Bytes frame = link.encode_obstacle_distance(od);
  // node-mavlink 2.3.0: MavLinkProtocolV2(7, 196).serialize(ObstacleDistance{...}, 42).
  const std::string hex =
      "fda700002a07c44a010015cd5b07000000006400650066006700680069006a006b006c006d006e006f00"
      "70007100720073007400750076007700780079007a007b007c007d007e007f00800081008200830084"
      "00850086008700880089008a008b008c008d008e008f0090009100920093009400950096009700980099"
      "009a009b009c009d009e009f00ffffffffffffffffffffffffffffffffffffffffffffffff1400e803"
      "04010000a03f008031c20c410d";
  EXPECT_EQ(frame, from_hex(hex));
  EXPECT_EQ(frame.size(), 10u + 167u + 2u);
}

TEST(MavlinkFrame, TrailingZerosAreTruncated) {
  ObstacleDistance od;
  od.distances_cm.fill(0);
  od.distances_cm[3] = 7;
  od.sensor_type = 0;
  od.increment_deg = 0;  // uint8 increment still 1
  od.angle_offset_deg = 0;
  od.frame = 0;
  const Bytes p = mavlink::obstacle_distance_payload(od);
  EXPECT_EQ(mavlink::truncated_length(p), 158u);  // up to the uint8 increment at 157
  const Bytes frame = mavlink::encode_frame(330, 23, p, 0, 1, 196);
  EXPECT_EQ(frame[1], 158);
  EXPECT_EQ(frame.size(), 10u + 158u + 2u);
  // The checksum covers the truncated payload only.
  Bytes body(frame.begin() + 1, frame.end() - 2);
  body.push_back(23);
  const std::uint16_t crc = crc_bitwise(body);
  EXPECT_EQ(frame[frame.size() - 2], crc & 0xFF);
  EXPECT_EQ(frame[frame.size() - 1], crc >> 8);

  EXPECT_EQ(mavlink::truncated_length(Bytes(9, 0)), 1u);  // at least one byte stays
  const Bytes zeros = mavlink::encode_frame(0, 50, Bytes(9, 0), 0, 1, 1);
  EXPECT_EQ(zeros[1], 1);
  EXPECT_EQ(zeros.size(), 13u);
  EXPECT_EQ(mavlink::truncated_length({1, 0, 2, 0, 0}), 3u);
}

TEST(MavlinkFrame, MessageIdIsLittleEndian24Bit) {
  const Bytes f = mavlink::encode_frame(0x123456, 0, {1}, 0, 1, 1);
  EXPECT_EQ(f[7], 0x56);
  EXPECT_EQ(f[8], 0x34);
  EXPECT_EQ(f[9], 0x12);
  EXPECT_THROW(mavlink::encode_frame(0x1000000, 0, {1}, 0, 1, 1), Error);
  EXPECT_THROW(mavlink::encode_frame(0, 0, {}, 0, 1, 1), Error);
  EXPECT_THROW(mavlink::encode_frame(0, 0, Bytes(256, 1), 0, 1, 1), Error);
}

TEST(MavlinkLink, SequenceWrapsAfter255) {
  MavlinkLink link;
  EXPECT_EQ(link.sysid(), 1);
  EXPECT_EQ(link.compid(), 196);
  link.set_next_seq(254);
  std::vector<int> seqs;
  for (int i = 0; i < 4; ++i) seqs.push_back(link.encode_obstacle_distance(sample_fan())[4]);
  EXPECT_EQ(seqs, (std::vector<int>{254, 255, 0, 1}));
  EXPECT_EQ(link.next_seq(), 2);
}

TEST(MavlinkLink, HeartbeatOncePerSecond) {
  MavlinkLink link(3, 197);
  const auto ids = [&](double t) {
    std::vector<int> out;
    for (const MavlinkFrame& f : link.encode(sample_fan(), t)) {
      EXPECT_EQ(f[5], 3);
      EXPECT_EQ(f[6], 197);
      out.push_back(f[7] | f[8] << 8 | f[9] << 16);
    }
    return out;
  };
  const std::vector<int> hb_od = {0, 330}, od = {330};
  EXPECT_EQ(ids(100.0), hb_od);  // the first call always has one
  EXPECT_EQ(ids(100.5), od);
  EXPECT_EQ(ids(100.99), od);
  EXPECT_EQ(ids(101.0), hb_od);
  EXPECT_EQ(ids(101.9), od);
  EXPECT_EQ(ids(103.5), hb_od);
  EXPECT_EQ(ids(50.0), hb_od);  // clock went back: start again
  EXPECT_EQ(ids(50.1), od);
  EXPECT_EQ(link.next_seq(), 12);  // every frame took a sequence number
}

TEST(MavlinkFileSink, AppendsFramesAcrossSinks) {
  const std::string dir = testkit::scratch_dir("mavlink_file_sink");
  const std::string path = dir + "/frames.bin";
  MavlinkLink link;
  const MavlinkFrame a = link.encode_heartbeat(), b = link.encode_obstacle_distance(sample_fan());
  {
    MavlinkFileSink sink(path);
    EXPECT_EQ(sink.describe(), path);
    sink.write(a);
  }
  MavlinkFileSink(path).write(b);
  std::ifstream in(path, std::ios::binary);
  const Bytes got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Bytes expected = a;
  expected.insert(expected.end(), b.begin(), b.end());
  EXPECT_EQ(got, expected);
}

TEST(MavlinkFileSink, UnwritablePathNamesTheFile) {
  const std::string path = testkit::scratch_dir("mavlink_file_bad") + "/no/such/dir/f.bin";
  try {
    MavlinkFileSink sink(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

/// A UDP socket bound to 127.0.0.1 on an ephemeral port.
class LoopbackReceiver {
 public:
  LoopbackReceiver() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    socklen_t len = sizeof a;
    ok_ = ok_ && ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0;
    port_ = ntohs(a.sin_port);
  }
  ~LoopbackReceiver() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  int port() const { return port_; }
  /// One datagram, or empty after `timeout_ms`.
  Bytes receive(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) != 1) return {};
    Bytes buf(2048);
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
    buf.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return buf;
  }

 private:
  int fd_ = -1, port_ = 0;
  bool ok_ = false;
};

TEST(MavlinkUdpSink, LoopbackReceivesOneDatagramPerFrame) {
  LoopbackReceiver rx;
  ASSERT_TRUE(rx.ok()) << "cannot bind a UDP socket on 127.0.0.1";
  const std::string spec = "udp:127.0.0.1:" + std::to_string(rx.port());
  std::vector<std::unique_ptr<MavlinkSink>> sinks;
  sinks.push_back(std::make_unique<MavlinkUdpSink>(spec));
  EXPECT_EQ(sinks.front()->describe(), spec);
  MavlinkOutput out(MavlinkLink(1, 196), std::move(sinks));
  out.publish(sample_fan(), 0.0);  // HEARTBEAT + OBSTACLE_DISTANCE
  const Bytes hb = rx.receive(2000), od = rx.receive(2000);
  ASSERT_EQ(hb.size(), 10u + 9u + 2u);
  EXPECT_EQ(hb[7], 0);
  ASSERT_EQ(od.size(), 10u + 167u + 2u);
  MavlinkLink reference(1, 196);
  reference.set_next_seq(1);
  EXPECT_EQ(od, reference.encode_obstacle_distance(sample_fan()));
}

TEST(MavlinkUdpSink, BadSpecsAreInvalidArguments) {
  for (const std::string spec : {"", "udp:", "udp:host", "tcp:127.0.0.1:14550", "udp::14550",
                                 "udp:host:0", "udp:host:65536", "udp:host:12x", "udp:host:"}) {
    try {
      MavlinkUdpSink sink(spec);
      ADD_FAILURE() << "no error for '" << spec << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("'" + spec + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("udp:HOST:PORT"), std::string::npos) << e.what();
    }
  }
  const UdpEndpoint v6 = MavlinkUdpSink::parse_spec("udp:[::1]:14580");
  EXPECT_EQ(v6.host, "::1");
  EXPECT_EQ(v6.port, 14580);
}

}  // namespace
}  // namespace uav
