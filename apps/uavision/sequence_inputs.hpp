// The inputs of `uavision sequence` checked before anything is written: the options, the
// trajectory and its frame, the frame source, and the pose of each frame.
#pragma once
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "frame_source.hpp"
#include "map_flags.hpp"
#include "mavlink_options.hpp"
#include "stereo_shared.hpp"
#include "uav/poses.hpp"

namespace uav::cli {

/// Every option of `uavision sequence`.
struct SequenceArgs {
  std::string camera = "stereo";  ///< stereo | mono
  std::string calib, calib_right, left_dir, right_dir, frames_dir, video;
  std::optional<int> camera_index;
  std::string poses, poses_format, poses_frame, goal, out;
  std::string up = "0,0,1";
  std::optional<double> time_offset;  ///< trajectory time of the first video/camera frame
  bool poses_by_index = false;
  int max_frames = 0;
  double realtime_fps = 0;  ///< 0: every frame, as fast as it goes
  int queue = 1;            ///< --realtime queue capacity
  double min_baseline = 0.05;
  StereoFlags tuning;  ///< stereo: the pipeline's tuning flags
  MapFlags map;        ///< --map-max-sigma, --goal-tolerance
  BackendFlags flags;
  MavlinkOptions mavlink;
};

/// The checked inputs.
struct SequenceInputs {
  bool mono = false;
  std::unique_ptr<FrameSource> source;
  std::string source_name;  ///< "directories", "video FILE", "camera N"
  std::vector<Pose> traj;
  /// Added to a video or camera frame's time to get the trajectory time (0 for directories,
  /// whose frame names are trajectory times).
  double time_offset_s = 0;
  std::optional<cv::Vec3d> goal;
  cv::Vec3d up;
  bool body = false;                                       ///< the trajectory is of the body
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();  ///< camera to body
};

/// Checks what the options alone decide (one input that suits the camera, vectors, counts,
/// the stereo tuning flags); run while the command line is parsed. Throws
/// Error{InvalidArgument} naming the option.
void check_sequence_args(const SequenceArgs& a);

/// Checks the options, reads the trajectory and opens the frame source. Throws
/// Error{InvalidArgument} (usage) or Error{Io} naming the option.
SequenceInputs read_sequence_inputs(const SequenceArgs& a);

/// The sensor-to-world pose of frame `f` (trajectory pose by index or interpolated at the
/// frame's time, composed with T_BS for a body trajectory); nullopt outside the trajectory.
/// `stamp_s` gets the trajectory time used.
std::optional<Eigen::Isometry3d> frame_pose(const SequenceArgs& a, const SequenceInputs& in,
                                            const SourceFrame& f, double& stamp_s);

}  // namespace uav::cli
