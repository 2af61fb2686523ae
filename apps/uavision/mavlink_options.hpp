// --mavlink* flags shared by the subcommands that publish obstacle fans to an autopilot.
#pragma once
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "uav/mavlink_sink.hpp"
#include "uav/mavlink_transport.hpp"
#include "uav/obstacle_distance.hpp"

namespace uav::cli {

/// What the --mavlink* flags ask for.
struct MavlinkOptions {
  std::string link;              ///< --mavlink udp:HOST:PORT | udpin:IP:PORT | serial:DEVICE:BAUD
  std::string file;              ///< --mavlink-file FILE (raw frames appended)
  double height_band_m = 1.0;    ///< --mavlink-height-band, metres either side of the camera
  double max_distance_m = 10.0;  ///< --mavlink-max-distance, metres
  int sysid = mavlink::kDefaultSystemId;           ///< --mavlink-sysid
  int compid = mavlink::kCompIdObstacleAvoidance;  ///< --mavlink-compid

  /// True when --mavlink or --mavlink-file was given.
  bool enabled() const { return !link.empty() || !file.empty(); }
  /// Obstacle fan parameters: band and max distance from the flags, the rest default.
  ObstacleDistanceParams params() const;
};

/// Adds --mavlink, --mavlink-file, --mavlink-height-band, --mavlink-max-distance,
/// --mavlink-sysid, --mavlink-compid to `cmd` (a "MAVLink output" group), storing into `o`.
/// Malformed values are CLI11 parse errors (exit code 2).
void add_mavlink_options(CLI::App* cmd, MavlinkOptions& o);

/// The sinks the options ask for: the link first (open_mavlink_transport), then the file. Throws
/// Error (InvalidArgument for a bad endpoint, Io for a file that cannot be opened).
std::vector<std::unique_ptr<MavlinkSink>> make_mavlink_sinks(const MavlinkOptions& o);

/// A MavlinkOutput with the options' ids and sinks, or nullptr when !o.enabled().
std::unique_ptr<MavlinkOutput> make_mavlink_output(const MavlinkOptions& o);

}  // namespace uav::cli
