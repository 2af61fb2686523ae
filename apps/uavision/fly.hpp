// `uavision fly`: the live loop beside an autopilot - frames in (camera, video, directories
// or the simulator), the vehicle's pose from MAVLink (or a file), a levelled obstacle fan out,
// a global map and a path to --goal.
#pragma once
#include <optional>
#include <string>

#include "commands.hpp"
#include "map_flags.hpp"
#include "mavlink_options.hpp"
#include "stereo_shared.hpp"

namespace uav::cli {

/// Every option of `uavision fly`.
struct FlyArgs {
  std::string calib, calib_right, left_dir, right_dir, video, sim;
  std::optional<int> camera_index;
  double realtime_fps = 0;  ///< --left-dir / --video: frame rate (0: as fast as they are read)
  std::string pose;         ///< mavlink | FILE | none (default: mavlink with --mavlink)
  std::string camera_mount = "0,0,0";
  std::string up = "0,0,1";  ///< --pose FILE: the trajectory's world up (MAVLink: NED, up = -D)
  std::string goal, out;
  double duration_s = 0;  ///< 0: until the source ends or SIGINT / SIGTERM
  StereoFlags tuning;
  MapFlags map;  ///< --map-max-sigma, --goal-tolerance (shared with sequence)
  BackendFlags flags;
  MavlinkOptions mavlink;
  /// Options given on the command line (for the "does not apply to this mode" checks).
  std::vector<std::string> given;
};

/// Checks what the options alone decide: one source, the options that apply to it, vectors,
/// the stereo flags. Throws Error{InvalidArgument} naming the option.
void check_fly_args(const FlyArgs& a);

/// Runs the loop; returns the exit code. Writes --out DIR on the way (frames.jsonl) and at the
/// end, also after SIGINT / SIGTERM (summary.json, path.json, map files).
int run_fly(const FlyArgs& a);

}  // namespace uav::cli
