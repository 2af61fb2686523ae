// Camera and body poses: TUM trajectories, EuRoC ground truth, interpolation, EuRoC T_BS.
#pragma once
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace uav {

/// A timestamped rigid pose, sensor-to-world: a point x_s in the sensor (camera or body)
/// frame is at p + q * x_s in the world. Camera frames are x right, y down, z forward.
struct Pose {
  double t = 0;                                           ///< seconds
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            ///< metres
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< unit quaternion
};

/// Reads a TUM trajectory: one pose per line, "timestamp tx ty tz qx qy qz qw" (seconds,
/// metres), whitespace-separated; blank lines and lines starting with '#' are skipped.
/// Quaternions are normalised; a norm off 1 by more than 1e-3 adds a warning
/// "<file>:<line>: ..." to `warnings` (when given). Throws Error{Io} "<file>:<line>: ..." for
/// a wrong column count, a non-number, a non-finite value, a zero quaternion, a timestamp not
/// after the previous one, or a file with no poses; Error{Io} for a missing file.
std::vector<Pose> read_tum_trajectory(const std::string& path,
                                      std::vector<std::string>* warnings = nullptr);

/// Reads EuRoC ground truth (state_groundtruth_estimate0/data.csv layout):
/// "time_ns,px,py,pz,qw,qx,qy,qz[,...]", comma-separated, header lines starting with '#'.
/// At least 8 columns; extra columns (velocity, biases) are ignored. Errors and warnings as
/// read_tum_trajectory.
std::vector<Pose> read_euroc_groundtruth(const std::string& path,
                                         std::vector<std::string>* warnings = nullptr);

/// Writes poses atomically in TUM format with a '#' header line: time with the decimals a
/// double holds at its magnitude (at most 9; 6 for 1.4e9 s), the rest with 9 significant
/// digits. Throws Error{Io}.
void write_tum_trajectory(const std::string& path, const std::vector<Pose>& poses);

/// Pose at time t: linear interpolation of the position and slerp of the rotation between
/// the two poses around t (`traj` sorted by time, as the readers return it). nullopt when t
/// is outside [front.t, back.t] or traj is empty.
std::optional<Pose> interpolate_pose(const std::vector<Pose>& traj, double t);

/// The pose as an isometry (sensor-to-world).
Eigen::Isometry3d to_isometry(const Pose& pose);
/// The isometry as a Pose at time t (rotation re-orthonormalised through a quaternion).
Pose to_pose(double t, const Eigen::Isometry3d& T);

/// T_BS (sensor-to-body) from an EuRoC/ASL sensor.yaml; camera pose in the world is
/// T_WC = T_WB * T_BS. Throws Error{Io} / Error{InvalidArgument} naming the file and T_BS
/// (missing, not 4x4, not rigid).
Eigen::Isometry3d read_euroc_T_BS(const std::string& sensor_yaml);

}  // namespace uav
