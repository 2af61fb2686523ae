// Ground removal for the monocular merge: a RANSAC plane through the triangulated points
// whose normal is near the camera's "up" direction.
#pragma once
#include <vector>

#include "uav/mono_detector.hpp"

namespace uav::mono {

/// Flags the points lying on the ground plane: the plane with the most inliers among planes
/// through 3 sample points whose normal is within p.ground_max_tilt_deg of p.up_camera and
/// which lies below the camera centre. A point is an inlier when its distance to the plane is
/// at most p.ground_tolerance_m + p.ground_tolerance_ratio * z. No plane (all false) when the
/// best has fewer than p.ground_min_points inliers. Deterministic (fixed sampling seed).
/// `plane`, when given, receives (n, d) of that plane (n.X + d = 0, n towards up_camera, d > 0
/// the camera's height), or all zeros without one.
std::vector<bool> ground_points(const std::vector<const MonoPoint*>& pts, const MonoParams& p,
                                cv::Vec4d* plane = nullptr);

}  // namespace uav::mono
