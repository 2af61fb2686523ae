// A live MAVLink connection to an autopilot: one link (transport) read on its own thread,
// HEARTBEAT at start and once a second, sends that never throw (failures are counted).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "uav/mavlink_receive.hpp"
#include "uav/mavlink_sink.hpp"

namespace uav {

/// Seconds on the steady clock (any origin, monotonic): the local time base of capture and
/// arrival times.
double steady_seconds();

/// Link counters for summary.json and the status line.
struct MavlinkCounters {
  std::uint64_t sent = 0, send_errors = 0;
  std::uint64_t received = 0, crc_errors = 0, truncated = 0, unknown = 0, read_errors = 0;
  std::string last_error;  ///< the last send or read failure ("" when none)
};

/// Owns the link and a reader thread. The reader parses what arrives (MavlinkParser),
/// calls the handler for each accepted message with its arrival time (steady_seconds()),
/// and sends the HEARTBEAT (first one in the constructor, before any frame is processed,
/// then every second, so the autopilot learns this companion's address). Every send is
/// serialised by one mutex and counted; a failed send is retried only by the next message.
/// A read failure (a serial device that went away) is counted and reading resumes 0.5 s later.
class MavlinkConnection {
 public:
  using Handler = std::function<void(const mavlink::Message&, double arrival_s)>;

  /// Starts the reader. `extra_sinks` (e.g. a --mavlink-file) receive every sent frame too.
  MavlinkConnection(std::unique_ptr<MavlinkTransport> transport, MavlinkLink link,
                    Handler on_message, std::vector<std::unique_ptr<MavlinkSink>> extra_sinks = {});
  /// Stops and joins the reader.
  ~MavlinkConnection();
  MavlinkConnection(const MavlinkConnection&) = delete;
  MavlinkConnection& operator=(const MavlinkConnection&) = delete;

  void send_obstacle_distance(const ObstacleDistance& od);
  void send_timesync(const mavlink::Timesync& t);
  void send_heartbeat();
  MavlinkCounters counters() const;
  std::string describe() const { return describe_; }

 private:
  void read_loop();

  MavlinkTransport* transport_;  // owned by out_'s sinks
  std::string describe_;
  Handler handler_;
  mutable std::mutex send_mutex_;
  MavlinkOutput out_;
  MavlinkParser parser_;  // reader thread only
  mutable std::mutex stats_mutex_;
  MavlinkParserStats parsed_;
  std::uint64_t read_errors_ = 0;
  std::string last_read_error_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
};

}  // namespace uav
