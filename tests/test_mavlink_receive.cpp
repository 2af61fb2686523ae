// MAVLink receiver: frames built byte by byte (v1, v2, truncated payloads, signatures), bad
// CRC / truncated / garbage / unknown counted and skipped, the decoders' field offsets, the
// pose tracker's time base and interpolation, and the links' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "support/udp_loopback.hpp"
#include "uav/error.hpp"
#include "uav/mavlink_pose.hpp"
#include "uav/mavlink_receive.hpp"
#include "uav/mavlink_transport.hpp"

namespace uav {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// Bit-by-bit CRC-16/MCRF4XX, independent of the library's byte-wise formula.
std::uint16_t crc_bits(const Bytes& data, std::size_t from, std::size_t to, std::uint8_t extra) {
  std::uint16_t crc = 0xFFFF;
  auto add = [&crc](std::uint8_t b) {
    crc ^= b;
    for (int i = 0; i < 8; ++i)
      crc = (crc & 1) ? std::uint16_t((crc >> 1) ^ 0x8408) : std::uint16_t(crc >> 1);
  };
  for (std::size_t i = from; i < to; ++i) add(data[i]);
  add(extra);
  return crc;
}

void le(Bytes& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(std::uint8_t(v >> (8 * i)));
}
void f32(Bytes& b, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  le(b, u, 4);
}

/// A v2 frame by hand; `crc_extra` as published (not from the library's tables).
Bytes v2_frame(std::uint32_t msgid, const Bytes& payload, std::uint8_t crc_extra,
               std::uint8_t seq = 7, bool signed_frame = false) {
  Bytes f = {0xFD, std::uint8_t(payload.size()), std::uint8_t(signed_frame ? 1 : 0), 0, seq, 1, 1};
  le(f, msgid, 3);
  f.insert(f.end(), payload.begin(), payload.end());
  le(f, crc_bits(f, 1, f.size(), crc_extra), 2);
  if (signed_frame) f.insert(f.end(), 13, 0xAB);
  return f;
}

Bytes v1_frame(std::uint8_t msgid, const Bytes& payload, std::uint8_t crc_extra) {
  Bytes f = {0xFE, std::uint8_t(payload.size()), 3, 1, 1, msgid};
  for (std::uint8_t b : payload) f.push_back(b);  // (insert trips GCC 12's -Warray-bounds)
  le(f, crc_bits(f, 1, f.size(), crc_extra), 2);
  return f;
}

Bytes local_position(std::uint32_t ms, float x, float y, float z) {
  Bytes p;
  le(p, ms, 4);
  for (float v : {x, y, z, 0.5f, -0.25f, 0.0f}) f32(p, v);
  return p;
}

Bytes attitude(std::uint32_t ms, float w, float x, float y, float z) {
  Bytes p;
  le(p, ms, 4);
  for (float v : {w, x, y, z, 0.1f, 0.2f, 0.3f}) f32(p, v);
  return p;
}

struct Collected {
  std::vector<mavlink::Message> messages;
  MavlinkParser::Handler handler() {
    return [this](const mavlink::Message& m) { messages.push_back(m); };
  }
};

TEST(MavlinkParser, DecodesAV2LocalPositionNedBuiltByHand) {
  const Bytes f = v2_frame(32, local_position(123456, 1.5f, -2.0f, -3.25f), 185);
  MavlinkParser p;
  Collected c;
  p.feed(f.data(), f.size(), c.handler());
  ASSERT_EQ(c.messages.size(), 1u);
  EXPECT_EQ(c.messages[0].seq, 7);
  EXPECT_TRUE(c.messages[0].v2);
  const auto lp = mavlink::decode_local_position_ned(c.messages[0]);
  ASSERT_TRUE(lp);
  EXPECT_EQ(lp->time_boot_ms, 123456u);
  EXPECT_EQ(lp->x, 1.5f);
  EXPECT_EQ(lp->y, -2.0f);
  EXPECT_EQ(lp->z, -3.25f);
  EXPECT_EQ(lp->vx, 0.5f);
  EXPECT_EQ(lp->vy, -0.25f);
  EXPECT_FALSE(mavlink::decode_attitude_quaternion(c.messages[0]));
  EXPECT_EQ(p.stats().received, 1u);
  EXPECT_EQ(p.stats().crc_errors, 0u);
}

TEST(MavlinkParser, DecodesV1AttitudeAndTruncatedV2Payloads) {
  // v1: no truncation; v2: the trailing zero rates removed (MAVLink 2 truncation).
  const Bytes v1 = v1_frame(31, attitude(10, 0.5f, 0.5f, -0.5f, 0.5f), 246);
  Bytes payload = attitude(20, 1, 0, 0, 0);
  payload.resize(20);  // time_boot_ms + q: the rates are zero
  const Bytes v2 = v2_frame(31, payload, 246);
  MavlinkParser p;
  Collected c;
  p.feed(v1.data(), v1.size(), c.handler());
  p.feed(v2.data(), v2.size(), c.handler());
  ASSERT_EQ(c.messages.size(), 2u);
  EXPECT_FALSE(c.messages[0].v2);
  const auto a = mavlink::decode_attitude_quaternion(c.messages[0]);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->q[2], -0.5f);
  EXPECT_EQ(a->rates[2], 0.3f);
  const auto b = mavlink::decode_attitude_quaternion(c.messages[1]);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->time_boot_ms, 20u);
  EXPECT_EQ(b->q[0], 1.0f);
  EXPECT_EQ(b->rates[0], 0.0f);
}

Bytes euler_attitude(std::uint32_t ms, float roll, float pitch, float yaw) {
  Bytes p;
  le(p, ms, 4);
  for (float v : {roll, pitch, yaw, 0.01f, -0.02f, 0.03f}) f32(p, v);
  return p;
}

/// Body FRD to NED of aeronautical Euler angles, written out element by element.
Eigen::Matrix3d dcm(double r, double p, double y) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p),
               cy = std::cos(y), sy = std::sin(y);
  Eigen::Matrix3d m;
  m << cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy,  //
      cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy,   //
      -sp, sr * cp, cr * cp;
  return m;
}

TEST(MavlinkParser, DecodesArduPilotsEulerAttitudeV1AndV2) {
  // ATTITUDE (30), CRC_EXTRA 39 as published; v1 whole, v2 with the zero yawspeed cut off.
  const Bytes v1 = v1_frame(30, euler_attitude(4321, 0.25f, -0.5f, 3.0f), 39);
  Bytes payload = euler_attitude(4330, 0.0f, 0.125f, -1.0f);
  payload.resize(24);
  const Bytes v2 = v2_frame(30, payload, 39);
  MavlinkParser p;
  Collected c;
  p.feed(v1.data(), v1.size(), c.handler());
  p.feed(v2.data(), v2.size(), c.handler());
  ASSERT_EQ(c.messages.size(), 2u);
  const auto a = mavlink::decode_attitude(c.messages[0]);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->time_boot_ms, 4321u);
  EXPECT_EQ(a->roll, 0.25f);
  EXPECT_EQ(a->pitch, -0.5f);
  EXPECT_EQ(a->yaw, 3.0f);
  EXPECT_EQ(a->rates[0], 0.01f);
  EXPECT_EQ(a->rates[2], 0.03f);
  EXPECT_FALSE(mavlink::decode_attitude_quaternion(c.messages[0]));
  const auto b = mavlink::decode_attitude(c.messages[1]);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->pitch, 0.125f);
  EXPECT_EQ(b->yaw, -1.0f);
  EXPECT_EQ(b->rates[1], -0.02f);
  EXPECT_EQ(b->rates[2], 0.0f);  // the truncated field reads zero
  // A flipped bit is a CRC error, as for the other messages.
  Bytes bad = v1;
  bad[9] ^= 0x10;
  MavlinkParser q;
  Collected d;
  q.feed(bad.data(), bad.size(), d.handler());
  EXPECT_TRUE(d.messages.empty());
  EXPECT_EQ(q.stats().crc_errors, 1u);
}

TEST(MavlinkParser, TimesyncSystemTimeOdometryAndSignedFrames) {
  Bytes ts;
  le(ts, std::uint64_t(-5), 8);
  le(ts, 987654321, 8);
  Bytes st;
  le(st, 1700000000000000ull, 8);
  le(st, 4242, 4);
  Bytes od(230, 0);
  for (int i = 0; i < 8; ++i) od[i] = std::uint8_t(i + 1);  // time_usec
  std::memcpy(od.data() + 8, "\x00\x00\x80\x3f", 4);        // x = 1.0f
  od[228] = 1;                                              // frame_id LOCAL_NED
  od[229] = 12;                                             // child BODY_FRD
  Bytes stream;
  for (const Bytes& f :
       {v2_frame(111, ts, 34, 1, true), v2_frame(2, st, 137), v2_frame(331, od, 91)})
    stream.insert(stream.end(), f.begin(), f.end());
  MavlinkParser p;
  Collected c;
  p.feed(stream.data(), stream.size(), c.handler());
  ASSERT_EQ(c.messages.size(), 3u);
  const auto t = mavlink::decode_timesync(c.messages[0]);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->tc1, -5);
  EXPECT_EQ(t->ts1, 987654321);
  const auto s = mavlink::decode_system_time(c.messages[1]);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->time_unix_usec, 1700000000000000ull);
  EXPECT_EQ(s->time_boot_ms, 4242u);
  const auto o = mavlink::decode_odometry(c.messages[2]);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->time_usec, 0x0807060504030201ull);
  EXPECT_EQ(o->x, 1.0f);
  EXPECT_EQ(o->frame_id, 1);
  EXPECT_EQ(o->child_frame_id, 12);
}

TEST(MavlinkParser, BadCrcGarbageUnknownAndTruncatedAreCountedAndSkipped) {
  const Bytes good = v2_frame(32, local_position(1, 1, 2, 3), 185);
  Bytes bad = good;
  bad[12] ^= 0x01;                                        // one payload bit
  const Bytes unknown = v2_frame(76, Bytes(33, 9), 152);  // COMMAND_LONG: not parsed here
  Bytes stream = {0x00, 0x11, 0x22};                      // garbage
  for (const Bytes& f : {bad, unknown, good}) stream.insert(stream.end(), f.begin(), f.end());
  stream.insert(stream.end(), good.begin(), good.begin() + 15);  // cut off
  MavlinkParser p;
  Collected c;
  p.feed(stream.data(), stream.size(), c.handler());
  p.end_of_datagram();
  ASSERT_EQ(c.messages.size(), 1u);
  EXPECT_EQ(p.stats().received, 1u);
  EXPECT_EQ(p.stats().crc_errors, 1u);
  EXPECT_EQ(p.stats().unknown, 1u);
  EXPECT_EQ(p.stats().truncated, 1u);
  EXPECT_GE(p.stats().garbage_bytes, 3u);
  // Byte by byte (a serial stream) gives the same frames.
  MavlinkParser q;
  Collected d;
  for (std::uint8_t b : good) q.feed(&b, 1, d.handler());
  EXPECT_EQ(d.messages.size(), 1u);
}

TEST(MavlinkParser, ReadsBackTheEncodersFrames) {
  MavlinkLink link(3, 196);
  ObstacleDistance od;
  od.time_usec = 55;
  od.distances_cm[4] = 321;
  Bytes stream = link.encode_heartbeat();
  const Bytes f = link.encode_obstacle_distance(od);
  stream.insert(stream.end(), f.begin(), f.end());
  MavlinkParser p;
  Collected c;
  p.feed(stream.data(), stream.size(), c.handler());
  ASSERT_EQ(c.messages.size(), 2u);
  EXPECT_TRUE(mavlink::decode_heartbeat(c.messages[0]));
  EXPECT_EQ(c.messages[1].msgid, 330u);
  EXPECT_EQ(c.messages[1].payload[8 + 8], 321 & 0xFF);
  EXPECT_EQ(c.messages[1].sysid, 3);
}

mavlink::Message parsed(const Bytes& frame) {
  MavlinkParser p;
  Collected c;
  p.feed(frame.data(), frame.size(), c.handler());
  EXPECT_EQ(c.messages.size(), 1u);
  return c.messages.empty() ? mavlink::Message{} : c.messages[0];
}

TEST(MavlinkPoseTracker, InterpolatesAtTheCaptureTimeAndReportsAge) {
  MavlinkPoseTracker t;
  EXPECT_FALSE(t.pose_at(0));
  // Remote time = local + 100 s (arrival times, no delay): positions at remote 100.0 and 100.2.
  t.on_message(parsed(v2_frame(32, local_position(100000, 0, 0, -1), 185)), 0.0);
  t.on_message(parsed(v2_frame(32, local_position(100200, 2, 0, -1), 185)), 0.2);
  const float h = float(std::sqrt(0.5));
  t.on_message(parsed(v2_frame(31, attitude(100000, 1, 0, 0, 0), 246)), 0.0);
  t.on_message(parsed(v2_frame(31, attitude(100200, h, 0, 0, h), 246)), 0.2);  // yaw 90 deg
  EXPECT_EQ(t.time_source(), "arrival");
  const auto mid = t.pose_at(0.1);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->body_to_ned.translation().x(), 1.0, 1e-6);
  EXPECT_NEAR(mid->age_s, 0.0, 1e-9);
  const Eigen::Vector3d fwd = mid->body_to_ned.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), M_PI / 4, 1e-5);  // slerp half way
  const auto late = t.pose_at(0.9);
  ASSERT_TRUE(late);
  EXPECT_NEAR(late->age_s, 0.7, 1e-6);
  EXPECT_NEAR(late->body_to_ned.translation().x(), 2.0, 1e-6);
  EXPECT_EQ(*t.remote_usec(0.5), 100500000u);
  // The autopilot restarts: its boot time starts again; the history is dropped.
  t.on_message(parsed(v2_frame(32, local_position(50, 9, 9, 9), 185)), 0.3);
  EXPECT_EQ(t.resets(), 1u);
  EXPECT_FALSE(t.pose_at(0.3));  // no attitude since the restart
}

Bytes v2_attitude_euler(std::uint32_t ms, float r, float p, float y) {
  return v2_frame(30, euler_attitude(ms, r, p, y), 39);
}

TEST(MavlinkPoseTracker, EulerAttitudeUntilAQuaternionArrives) {
  MavlinkPoseTracker t;
  EXPECT_EQ(t.attitude_source(), "none");
  const float roll = 0.2f, pitch = -0.3f, yaw = 2.0f;
  t.on_message(parsed(v2_frame(32, local_position(1000, 1, 2, -3), 185)), 0.0);
  t.on_message(parsed(v2_attitude_euler(1000, roll, pitch, yaw)), 0.0);
  EXPECT_EQ(t.attitude_source(), "euler");
  const auto e = t.pose_at(0.0);
  ASSERT_TRUE(e);
  const Eigen::Matrix3d want = dcm(roll, pitch, yaw);
  EXPECT_LT((e->body_to_ned.linear() - want).cwiseAbs().maxCoeff(), 1e-6)
      << e->body_to_ned.linear() << "\nwant\n"
      << want;
  // Non-finite angles are ignored.
  t.on_message(parsed(v2_attitude_euler(1010, NAN, 0, 0)), 0.01);
  EXPECT_LT((t.pose_at(0.0)->body_to_ned.linear() - want).cwiseAbs().maxCoeff(), 1e-6);
  // The first ATTITUDE_QUATERNION wins from then on: later Euler samples change nothing.
  t.on_message(parsed(v2_frame(31, attitude(1020, 1, 0, 0, 0), 246)), 0.02);
  t.on_message(parsed(v2_attitude_euler(1030, roll, pitch, yaw)), 0.03);
  EXPECT_EQ(t.attitude_source(), "quaternion");
  const auto q = t.pose_at(0.03);
  ASSERT_TRUE(q);
  EXPECT_LT((q->body_to_ned.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
  // An autopilot restart (boot time back to zero) starts the choice again.
  t.on_message(parsed(v2_frame(32, local_position(20, 0, 0, 0), 185)), 0.04);
  t.on_message(parsed(v2_attitude_euler(20, 0, 0, yaw)), 0.04);
  EXPECT_EQ(t.resets(), 1u);
  EXPECT_EQ(t.attitude_source(), "euler");
  const Eigen::Vector3d fwd = t.pose_at(0.04)->body_to_ned.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), yaw, 1e-6);
}

TEST(MavlinkPoseTracker, TimesyncSetsTheOffsetAndRequestsAreAnswered) {
  MavlinkPoseTracker t;
  const mavlink::Timesync req = t.timesync_request(10.0);
  EXPECT_EQ(req.tc1, 0);
  Bytes reply;
  le(reply, std::uint64_t(500000000000ll), 8);  // the autopilot's 500 s at the midpoint
  le(reply, std::uint64_t(req.ts1), 8);
  t.on_message(parsed(v2_frame(111, reply, 34)), 10.02);  // 20 ms round trip
  EXPECT_EQ(t.time_source(), "timesync");
  EXPECT_NEAR(double(*t.remote_usec(10.01)), 500e6, 2.0);
  Bytes ask;
  le(ask, 0, 8);
  le(ask, 777, 8);
  const auto answer = t.on_message(parsed(v2_frame(111, ask, 34)), 11.0);
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->ts1, 777);
  EXPECT_EQ(answer->tc1, 11000000000ll);
}

TEST(MavlinkLinks, MissingSerialDeviceAndPortInUseAreClearErrors) {
  try {
    open_mavlink_transport("serial:/dev/uavision-no-such-tty:57600");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find("/dev/uavision-no-such-tty"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  try {
    open_mavlink_transport("serial:/dev/null:57600");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial device"), std::string::npos) << e.what();
  }
  const testkit::UdpLoopback taken;
  ASSERT_GE(taken.fd(), 0);
  const std::string spec = "udpin:127.0.0.1:" + std::to_string(taken.port());
  try {
    open_mavlink_transport(spec);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
  for (const std::string bad : {"serial:/dev/ttyS0:12345", "serial::57600", "udpin:1.2.3.4",
                                "tcp:1.2.3.4:5", "udpin:not-an-ip:14540"})
    EXPECT_THROW(open_mavlink_transport(bad), Error) << bad;
}

TEST(MavlinkLinks, UdpSendsAndReadsTheAnswerUdpinAnswersTheLastSender) {
  testkit::UdpLoopback probe;  // a free port, released for the udpin link
  const int port = probe.port();
  probe.close();
  auto server = open_mavlink_transport("udpin:127.0.0.1:" + std::to_string(port));
  EXPECT_THROW(server->write(Bytes{1, 2, 3}), Error);  // no peer yet
  auto client = open_mavlink_transport("udp:127.0.0.1:" + std::to_string(port));
  MavlinkLink link;
  client->write(link.encode_heartbeat());
  const Bytes got = server->read(2000);
  ASSERT_EQ(got.size(), 21u);
  server->write(Bytes{0xFD, 9});  // back to the client's socket
  EXPECT_EQ(client->read(2000), (Bytes{0xFD, 9}));
  EXPECT_TRUE(client->read(10).empty());
}

class FailingSink : public MavlinkSink {
 public:
  void write(const MavlinkFrame&) override { throw Error(ErrorCode::Io, "link down"); }
  std::string describe() const override { return "failing"; }
};

TEST(MavlinkOutput, SendFailuresAreCountedNotThrown) {
  std::vector<std::unique_ptr<MavlinkSink>> sinks;
  sinks.push_back(std::make_unique<FailingSink>());
  MavlinkOutput out(MavlinkLink(), std::move(sinks));
  EXPECT_NO_THROW(out.publish(ObstacleDistance{}, 0.0));  // HEARTBEAT + OBSTACLE_DISTANCE
  EXPECT_NO_THROW(out.publish(ObstacleDistance{}, 0.1));
  EXPECT_EQ(out.send_errors(), 3u);
  EXPECT_EQ(out.sent(), 0u);
  EXPECT_EQ(out.last_error(), "link down");
}

}  // namespace
}  // namespace uav
