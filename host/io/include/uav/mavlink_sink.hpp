// Where MAVLink frames go: a file of raw frames, a UDP endpoint, and a publisher that feeds
// an obstacle fan through a MavlinkLink to its sinks.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "uav/mavlink.hpp"

namespace uav {

/// Receives whole MAVLink frames, one at a time.
class MavlinkSink {
 public:
  virtual ~MavlinkSink() = default;
  /// Sends or stores one frame. Throws Error{Io} naming the destination on failure.
  virtual void write(const MavlinkFrame& frame) = 0;
  /// Where the frames go, e.g. "udp:127.0.0.1:14580" or the file path.
  virtual std::string describe() const = 0;
};

/// Appends raw frames to a file (created if missing; existing content is kept), the format
/// of a MAVLink byte stream that node-mavlink, pymavlink or Wireshark read back. Each frame
/// is written with one write(2) in O_APPEND mode, so a crash never leaves half a frame
/// behind another process's frames.
class MavlinkFileSink : public MavlinkSink {
 public:
  /// Opens `path` for appending. Throws Error{Io} naming the file when it cannot.
  explicit MavlinkFileSink(const std::string& path);
  ~MavlinkFileSink() override;
  MavlinkFileSink(const MavlinkFileSink&) = delete;
  MavlinkFileSink& operator=(const MavlinkFileSink&) = delete;

  void write(const MavlinkFrame& frame) override;
  std::string describe() const override { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// A UDP endpoint parsed from "udp:HOST:PORT".
struct UdpEndpoint {
  std::string host;  ///< name or address; "[v6addr]" brackets removed
  int port = 0;      ///< 1..65535
};

/// A link that sends frames (write(), throwing Error{Io} on failure) and reads what the other
/// side sends; write() and read() may be called from different threads. Opened from a spec by
/// open_mavlink_transport (mavlink_transport.hpp).
class MavlinkTransport : public MavlinkSink {
 public:
  /// Waits up to `timeout_ms` for input and returns it: one datagram for UDP, the bytes
  /// available for serial; empty on timeout. Throws Error{Io} naming the link when reading
  /// fails (a serial device that went away).
  virtual std::vector<std::uint8_t> read(int timeout_ms) = 0;
  /// True when read() returns whole datagrams (a frame never spans two reads).
  virtual bool datagrams() const = 0;
};

/// Sends each frame as one UDP datagram (POSIX sockets, IPv4 or IPv6) to a fixed endpoint,
/// e.g. PX4 SITL's onboard link udp:127.0.0.1:14580 or a MAVProxy / mavlink-router input, and
/// reads the datagrams that come back to its socket (bound to an ephemeral port).
class MavlinkUdpSink : public MavlinkTransport {
 public:
  /// Parses `spec` and resolves its host (first address getaddrinfo returns). Throws
  /// Error{InvalidArgument} for a malformed spec or a host that does not resolve, Error{Io}
  /// when no socket can be created.
  explicit MavlinkUdpSink(const std::string& spec);
  ~MavlinkUdpSink() override;
  MavlinkUdpSink(const MavlinkUdpSink&) = delete;
  MavlinkUdpSink& operator=(const MavlinkUdpSink&) = delete;

  /// Parses "udp:HOST:PORT" (HOST may be "[::1]"-style); no resolution. Throws
  /// Error{InvalidArgument} quoting the spec and the expected form.
  static UdpEndpoint parse_spec(const std::string& spec);

  void write(const MavlinkFrame& frame) override;
  std::string describe() const override { return spec_; }
  std::vector<std::uint8_t> read(int timeout_ms) override;
  bool datagrams() const override { return true; }

 private:
  std::string spec_;
  int fd_ = -1;
  std::vector<unsigned char> addr_;  ///< the resolved sockaddr
};

/// Sends obstacle fans as MAVLink: one link (ids, sequence, heartbeat pacing) shared by all
/// sinks, so every sink sees the same frames. A sink that fails does not stop the others nor
/// the caller: its failure is counted (send_errors, last_error) and the next frame is tried
/// again, so a lost link is survived.
class MavlinkOutput {
 public:
  MavlinkOutput(MavlinkLink link, std::vector<std::unique_ptr<MavlinkSink>> sinks)
      : link_(link), sinks_(std::move(sinks)) {}

  /// Encodes `od` at time `now_s` (seconds; a HEARTBEAT first when due) and writes every
  /// frame to every sink; never throws for a sink's failure.
  void publish(const ObstacleDistance& od, double now_s);
  /// Writes one frame to every sink, counting as publish does.
  void send(const MavlinkFrame& frame);

  MavlinkLink& link() { return link_; }
  const std::vector<std::unique_ptr<MavlinkSink>>& sinks() const { return sinks_; }
  std::uint64_t sent() const { return sent_; }                ///< frames written (per sink)
  std::uint64_t send_errors() const { return send_errors_; }  ///< writes that failed
  const std::string& last_error() const { return last_error_; }

 private:
  MavlinkLink link_;
  std::vector<std::unique_ptr<MavlinkSink>> sinks_;
  std::uint64_t sent_ = 0, send_errors_ = 0;
  std::string last_error_;
};

}  // namespace uav
