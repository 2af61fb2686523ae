// The per-frame pipelines of `uavision sequence`: stereo (the Guidance method on each pair) and
// mono (Lee et al. on consecutive frames), both giving 3-D points for the GlobalMap.
#pragma once
#include <Eigen/Geometry>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "frame_source.hpp"
#include "frame_stats.hpp"
#include "mavlink_options.hpp"
#include "uav/calibration.hpp"
#include "uav/mavlink_sink.hpp"
#include "uav/next_waypoint.hpp"
#include "uav/obstacle_distance.hpp"
#include "uav/runtime.hpp"
#include "uav/stereo_detector.hpp"

namespace uav::cli {

/// The depth noise of a stereo pipeline's points (GlobalMap's sensor model).
struct DepthNoise {
  double disparity_sigma_px = 0;   ///< the matcher's disparity sigma, pixels
  double focal_baseline_px_m = 0;  ///< f B of the rectified rig, pixel metres
  double point_spacing_rad = 0;    ///< angle between neighbouring points, radians
};

/// What a pipeline made of one frame.
struct FrameResult {
  Eigen::Isometry3d camera_to_world;  ///< the camera the points and pixels belong to
  std::vector<cv::Vec3f> points;      ///< 3-D points in that camera frame, metres
  /// Distance from the camera down to the ground, metres, when this frame measured it (the
  /// map's ground height is the median of the recent frames' measurements, GroundHeightFilter).
  std::optional<double> ground_below_m;
  /// The points' depth noise; unset: the points are exact.
  std::optional<DepthNoise> depth_noise;
  /// Parts of the image judged free now (next_waypoint); unset when the pipeline gives none
  /// (the next waypoint is then the path's carrot, status "map_only").
  std::optional<std::vector<FreeImageRegion>> free;
  nlohmann::json record;  ///< the frame's result (frames.jsonl line before the sequence fields)
  /// The frame's obstacle fan, levelled by the pose (stereo with a fan asked for; time_usec
  /// unset: the caller stamps it with the capture time).
  std::optional<ObstacleDistance> fan;
};

/// One pipeline over the frames of a sequence, in order. Single-threaded object.
class SequencePipeline {
 public:
  virtual ~SequencePipeline() = default;
  /// Runs on frame `f` whose sensor (the camera, or the body composed with T_BS) is at
  /// `sensor_to_world`; adds its stage times (ms) to `stats`.
  virtual FrameResult process(const SourceFrame& f, const Eigen::Isometry3d& sensor_to_world,
                              FrameStats& stats) = 0;
  /// Camera matrix of the images the results' pixels belong to.
  virtual cv::Matx33d camera_matrix() const = 0;
};

/// The stereo pipeline (StereoObstacleDetector with `params`) on rectified pairs of
/// `calib` (+ `calib_right` for EuRoC). Points are in the rectified left camera frame. With
/// `fan` (the --mavlink* options; null: none) each result carries the frame's obstacle fan,
/// levelled by the camera's roll and pitch in the world whose up is `up_world` (stereo_fan).
std::unique_ptr<SequencePipeline> make_stereo_pipeline(Runtime& rt, const std::string& calib,
                                                       const std::string& calib_right,
                                                       const StereoParams& params,
                                                       const MavlinkOptions* fan,
                                                       const cv::Vec3d& up_world);

/// The camera of the monocular pipeline (read_camera_intrinsics). Throws Error{InvalidArgument}
/// naming the file for an equidistant (fisheye) camera: the monocular pipeline undistorts with
/// OpenCV's radial-tangential model only.
CameraIntrinsics read_mono_intrinsics(const std::string& path);

/// Tuning of the monocular sequence pipeline.
struct MonoSequenceParams {
  /// A frame is paired with the last key frame once the camera moved at least this far
  /// (metres); the pair's CUR frame becomes the next key frame. Closer frames add no points.
  double min_baseline_m = 0.05;
  cv::Vec3d up_world{0, 0, 1};  ///< world up (unit), for the ground estimate and the detector
};

/// The monocular pipeline (MonoObstacleDetector with the camera's up taken from each pose) on
/// consecutive frames with intrinsics from `calib`. The ground is estimated per pair as the
/// 10th percentile of the point heights more than 0.3 m below the camera (at least 20 points).
std::unique_ptr<SequencePipeline> make_mono_pipeline(Runtime& rt, const std::string& calib,
                                                     const MonoSequenceParams& params);

}  // namespace uav::cli
