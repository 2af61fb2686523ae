// --mavlink* flags: definitions, validation and the sinks they ask for.
#include "mavlink_options.hpp"

#include "uav/error.hpp"

namespace uav::cli {

ObstacleDistanceParams MavlinkOptions::params() const {
  ObstacleDistanceParams p;
  p.height_band_m = height_band_m;
  p.max_distance_m = max_distance_m;
  return p;
}

void add_mavlink_options(CLI::App* cmd, MavlinkOptions& o) {
  CLI::Option_group* g = cmd->add_option_group(
      "MAVLink output", "OBSTACLE_DISTANCE (+ HEARTBEAT once a second) for PX4 / ArduPilot");
  const CLI::Validator endpoint(
      [](std::string& spec) -> std::string {
        try {
          check_mavlink_transport_spec(spec);
        } catch (const Error& e) {
          return e.what();
        }
        return {};
      },
      "LINK");
  g->add_option("--mavlink", o.link,
                "MAVLink link: udp:HOST:PORT (PX4 SITL: udp:127.0.0.1:14580), udpin:IP:PORT "
                "(listen, answer the last sender) or serial:DEVICE:BAUD (8N1)")
      ->check(endpoint);
  g->add_option("--mavlink-file", o.file, "append the raw MAVLink frames to FILE");
  g->add_option("--mavlink-height-band", o.height_band_m,
                "obstacles within +-M metres of the camera height count (default 1.0)")
      ->check(CLI::Range(0.01, 100.0));
  g->add_option("--mavlink-max-distance", o.max_distance_m,
                "farthest reported obstacle, metres (default 10; beyond = clear)")
      ->check(CLI::Range(0.5, 600.0));
  g->add_option("--mavlink-sysid", o.sysid, "MAVLink system id (default 1, the autopilot's)")
      ->check(CLI::Range(1, 255));
  g->add_option("--mavlink-compid", o.compid,
                "MAVLink component id (default 196, MAV_COMP_ID_OBSTACLE_AVOIDANCE)")
      ->check(CLI::Range(1, 255));
}

std::vector<std::unique_ptr<MavlinkSink>> make_mavlink_sinks(const MavlinkOptions& o) {
  std::vector<std::unique_ptr<MavlinkSink>> sinks;
  if (!o.link.empty()) sinks.push_back(open_mavlink_transport(o.link));
  if (!o.file.empty()) sinks.push_back(std::make_unique<MavlinkFileSink>(o.file));
  return sinks;
}

std::unique_ptr<MavlinkOutput> make_mavlink_output(const MavlinkOptions& o) {
  if (!o.enabled()) return nullptr;
  return std::make_unique<MavlinkOutput>(
      MavlinkLink(static_cast<std::uint8_t>(o.sysid), static_cast<std::uint8_t>(o.compid)),
      make_mavlink_sinks(o));
}

}  // namespace uav::cli
