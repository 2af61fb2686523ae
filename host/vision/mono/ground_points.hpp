// Ground removal for the monocular merge: a RANSAC plane through the triangulated points
// whose normal is near the camera's "up" direction.
#pragma once
#include <vector>

#include "uav/mono_detector.hpp"

namespace uav::mono {

/// Where the ray of x (from CUR's camera centre) meets the plane (n, d), against x's depth:
/// z - z_plane, with z_plane = -d / (n . x / z). Positive: x lies beyond the plane (below the
/// ground), negative: in front of it; -infinity when the ray never meets the plane ahead (at
/// or above the horizon). Measured along the ray because that is where a triangulated point
/// is uncertain: a far wall point just above the ground is metres in front of where its ray
/// meets the ground, while a far ground point is within its depth error of it.
double ground_depth_residual(const cv::Point3d& x, const cv::Vec4d& plane);

/// True when x is within p.ground_tolerance_m + p.ground_tolerance_ratio * z of the plane
/// along its ray (ground_depth_residual).
bool near_ground(const cv::Point3d& x, const cv::Vec4d& plane, const MonoParams& p);

/// Flags the points lying on the ground plane: the plane with the most inliers among planes
/// through 3 sample points below the camera centre (against p.up_camera) whose normal is within
/// p.ground_max_tilt_deg of p.up_camera and which lies below the camera centre. A point is an
/// inlier when near_ground. No plane (all false) when the best has fewer than p.ground_min_points
/// inliers. Deterministic (fixed sampling seed). `plane`, when given, receives (n, d) of that plane
/// (n.X + d = 0, n towards up_camera, d > 0 the camera's height), or all zeros without one.
std::vector<bool> ground_points(const std::vector<const MonoPoint*>& pts, const MonoParams& p,
                                cv::Vec4d* plane = nullptr);

}  // namespace uav::mono
