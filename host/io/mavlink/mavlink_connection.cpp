// MavlinkConnection: reader thread, heartbeat pacing, counted sends.
#include "uav/mavlink_connection.hpp"

#include <chrono>

#include "uav/error.hpp"

namespace uav {

namespace {

constexpr int kReadTimeoutMs = 50;
constexpr double kHeartbeatPeriodS = 1.0;
constexpr double kReadRetryS = 0.5;

std::vector<std::unique_ptr<MavlinkSink>> with_transport(
    std::unique_ptr<MavlinkTransport> t, std::vector<std::unique_ptr<MavlinkSink>> extra) {
  std::vector<std::unique_ptr<MavlinkSink>> sinks;
  sinks.push_back(std::move(t));
  for (auto& s : extra) sinks.push_back(std::move(s));
  return sinks;
}

}  // namespace

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

MavlinkConnection::MavlinkConnection(std::unique_ptr<MavlinkTransport> transport, MavlinkLink link,
                                     Handler on_message,
                                     std::vector<std::unique_ptr<MavlinkSink>> extra_sinks)
    : transport_(transport.get()),
      describe_(transport->describe()),
      handler_(std::move(on_message)),
      out_(link, with_transport(std::move(transport), std::move(extra_sinks))) {
  send_heartbeat();
  reader_ = std::thread([this] { read_loop(); });
}

MavlinkConnection::~MavlinkConnection() {
  stop_ = true;
  reader_.join();
}

void MavlinkConnection::send_heartbeat() {
  std::lock_guard<std::mutex> lock(send_mutex_);
  out_.send(out_.link().encode_heartbeat());
}

void MavlinkConnection::send_obstacle_distance(const ObstacleDistance& od) {
  std::lock_guard<std::mutex> lock(send_mutex_);
  out_.send(out_.link().encode_obstacle_distance(od));
}

void MavlinkConnection::send_timesync(const mavlink::Timesync& t) {
  std::lock_guard<std::mutex> lock(send_mutex_);
  MavlinkLink& l = out_.link();
  const std::uint8_t seq = l.next_seq();
  l.set_next_seq(static_cast<std::uint8_t>(seq + 1));
  out_.send(mavlink::encode_frame(mavlink::kMsgIdTimesync, mavlink::kCrcExtraTimesync,
                                  mavlink::timesync_payload(t), seq, l.sysid(), l.compid()));
}

MavlinkCounters MavlinkConnection::counters() const {
  MavlinkCounters c;
  {
    std::lock_guard<std::mutex> lock(send_mutex_);
    c.sent = out_.sent();
    c.send_errors = out_.send_errors();
    c.last_error = out_.last_error();
  }
  std::lock_guard<std::mutex> lock(stats_mutex_);
  c.received = parsed_.received;
  c.crc_errors = parsed_.crc_errors;
  c.truncated = parsed_.truncated;
  c.unknown = parsed_.unknown;
  c.read_errors = read_errors_;
  if (!last_read_error_.empty()) c.last_error = last_read_error_;
  return c;
}

void MavlinkConnection::read_loop() {
  double last_heartbeat = steady_seconds();
  const std::uint8_t own_sys = out_.link().sysid(), own_comp = out_.link().compid();
  const auto deliver = [&](const mavlink::Message& m) {
    if (m.sysid == own_sys && m.compid == own_comp) return;  // our own frames echoed back
    handler_(m, steady_seconds());
  };
  while (!stop_) {
    const double now = steady_seconds();
    if (now - last_heartbeat >= kHeartbeatPeriodS || now < last_heartbeat) {
      send_heartbeat();
      last_heartbeat = now;
    }
    try {
      const std::vector<std::uint8_t> bytes = transport_->read(kReadTimeoutMs);
      if (bytes.empty()) continue;
      parser_.feed(bytes.data(), bytes.size(), deliver);
      if (transport_->datagrams()) parser_.end_of_datagram();
      std::lock_guard<std::mutex> lock(stats_mutex_);
      parsed_ = parser_.stats();
    } catch (const Error& e) {
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++read_errors_;
        last_read_error_ = e.what();
      }
      for (double t0 = steady_seconds(); !stop_ && steady_seconds() - t0 < kReadRetryS;)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

}  // namespace uav
