// Two-view triangulation from known camera poses: linear (DLT), then Gauss-Newton on the
// reprojection error, with cheirality, reprojection and parallax checks.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav {

/// Pinhole intrinsics with optional distortion (OpenCV model, as cv::undistortPoints reads).
struct PinholeCamera {
  cv::Matx33d K;
  cv::Mat D;  ///< empty = no distortion
};

/// Checks applied to every triangulated point.
struct TriangulationParams {
  double max_reprojection_px = 2.0;  ///< in either view, after refinement
  double min_parallax_deg = 0.5;     ///< angle between the two rays at the point
  double min_depth_m = 0.1;          ///< in both cameras (cheirality)
  double max_depth_m = 60.0;
  /// Largest depth uncertainty, relative: |dz| / z caused by moving the point's image in view A
  /// by 1 px along its epipolar line (the depth error a 1 px matching error gives). Points
  /// near the epipole or far away for the baseline exceed it.
  double max_depth_uncertainty = 0.25;
  int refine_iterations = 5;
};

/// Why a point was rejected (or Ok).
enum class TriangulationStatus {
  Ok,
  BehindCamera,
  LowParallax,
  Reprojection,
  TooFar,
  Uncertain,
  Degenerate
};
const char* to_string(TriangulationStatus s) noexcept;

/// One triangulated correspondence.
struct TriangulatedPoint {
  cv::Point3d point;           ///< in the frame asked for (see triangulate_points)
  double reprojection_px = 0;  ///< the larger of the two views' errors
  double parallax_deg = 0;
  double depth_uncertainty = 0;  ///< |dz| / z per 1 px in view A (see max_depth_uncertainty)
  TriangulationStatus status = TriangulationStatus::Degenerate;
};

/// Triangulates pixel correspondences a[i] <-> b[i] seen by one camera at two poses
/// (camera-to-world isometries). Results are in camera B's frame (x right, y down, z forward).
/// Throws Error{InvalidArgument} when the two camera centres coincide (no baseline) or the
/// poses are not finite.
std::vector<TriangulatedPoint> triangulate_points(const PinholeCamera& cam,
                                                  const Eigen::Isometry3d& pose_a,
                                                  const Eigen::Isometry3d& pose_b,
                                                  const std::vector<cv::Point2f>& a,
                                                  const std::vector<cv::Point2f>& b,
                                                  const TriangulationParams& p = {});

}  // namespace uav
