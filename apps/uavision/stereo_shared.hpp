// Helpers shared by the subcommands that run the stereo pipeline over frames (stereo, sequence).
#pragma once
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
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
/// sequence, fly): matcher and its knobs, disparity range, bands, vehicle size, ground.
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

/// The frame's obstacle fan (MAVLink OBSTACLE_DISTANCE: obstacle_distance_from_stereo of the
/// result with the detector's rig and parameters and the options' band and range). When
/// `camera_to_world` (the rectified left camera's rotation into a world whose unit down is
/// `down_world`) is given, the fan is levelled by the camera's roll and pitch (orient_fan with
/// the camera as the body: azimuths relative to its heading). time_usec is left 0.
ObstacleDistance stereo_fan(const MavlinkOptions& options, const StereoObstacleDetector& det,
                            const StereoResult& r,
                            const std::optional<Eigen::Matrix3d>& camera_to_world = std::nullopt,
                            const Eigen::Vector3d& down_world = Eigen::Vector3d(0, 0, -1));

/// Publishes `od` through `out` with time_usec = `capture_s` (seconds: the frame's capture
/// time, see capture_seconds); HEARTBEATs are paced by the wall clock. Nothing when `out` is
/// null.
void publish_fan(MavlinkOutput* out, ObstacleDistance od, double capture_s);

/// Wall clock, seconds since the Unix epoch.
double wall_clock_s();

/// Capture time of a recorded frame file: its name read as nanoseconds (the ASL layout) when
/// it is one, else the wall clock now (the time it was read).
double capture_seconds(const std::filesystem::path& file);

}  // namespace uav::cli
