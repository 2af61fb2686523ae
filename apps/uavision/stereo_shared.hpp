// Helpers shared by the subcommands that run the stereo pipeline over frames (stereo, sequence).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame_stats.hpp"
#include "mavlink_options.hpp"
#include "uav/calibration.hpp"
#include "uav/stereo_detector.hpp"

namespace uav::cli {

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
