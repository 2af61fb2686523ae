// Helpers shared by the subcommands that run the stereo pipeline over frames (stereo, sequence).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame_stats.hpp"
#include "mavlink_options.hpp"
#include "uav/calibration.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_fan.hpp"

namespace CLI {
class App;
}

namespace uav::cli {

/// The stereo pipeline's tuning flags, one group for every subcommand that runs it (stereo,
/// sequence): matcher and its knobs, disparity range, bands, vehicle size, ground.
struct StereoFlags {
  std::string bands = "2.0,4.5", prefilter_cap = "31", lr_check, matcher = "sgm";
  std::string speckle = "off";
  double uav_diameter = 0.6, margin = 0.2, min_area = 0.08, min_range = 0.5;
  int num_disparities = 0, block_size = 9, texture_threshold = 10, uniqueness = -1;
  int sgm_paths = 4, sgm_p1 = 10, sgm_p2 = 120, input_bits = 0;
  bool keep_ground = false, hybrid_no_sift = false;

  void add_to(CLI::App* cmd);
  /// The detector parameters; throws Error{InvalidArgument} naming the flag.
  StereoParams params() const;
};

/// The image files (png jpg pgm ppm bmp tif tiff) of directory `dir`, in name order. Throws
/// Error{Io} naming `flag` and `dir` when it is not a directory or holds no image.
std::vector<std::filesystem::path> image_files(const std::string& dir, const char* flag);

/// Adds one frame's per-stage stereo times to `stats` (the summary.json latency stages).
void add_stereo_timing(FrameStats& stats, const StereoTiming& t);

/// Publishes the frame's obstacle fan (MAVLink OBSTACLE_DISTANCE: obstacle_distance_from_stereo
/// of the result with the detector's rig and parameters) through `out`, stamped with the wall
/// clock; does nothing when `out` is null.
void publish_stereo_fan(MavlinkOutput* out, const MavlinkOptions& options,
                        const StereoObstacleDetector& det, const StereoResult& r);

}  // namespace uav::cli
