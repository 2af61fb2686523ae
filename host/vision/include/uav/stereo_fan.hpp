// The obstacle fan (MAVLink OBSTACLE_DISTANCE) of a stereo result: which depth it reads and
// which columns the matcher measured.
#pragma once
#include <opencv2/core.hpp>

#include "uav/calibration.hpp"
#include "uav/obstacle_distance.hpp"
#include "uav/stereo_detector.hpp"

namespace uav {

/// The depth map of a stereo result as the obstacle fan reads it: r.depth without the pixels
/// the detector classified as ground (r.ground_mask) and without speckles - connected regions
/// (4-neighbours whose disparities differ by at most 1 px: r.disparity16 where the result
/// carries it, else f B / z) smaller than
/// max(20, W H / 8000) pixels, the isolated mismatches block matching leaves that a sector's
/// min_points rule alone cannot reject when a sector spans the whole image height.
cv::Mat stereo_fan_depth(const StereoResult& r, const RectifiedStereo& rig);

/// The columns of a `width`-wide rectified left image that the matcher of `stereo` (with its
/// resolved disparity range: StereoObstacleDetector::params()) can measure: SGM every column
/// some searched disparity reaches (x >= min_disparity), SAD and the matchers built on it only
/// those whose whole range fits (sad_valid_columns).
cv::Range stereo_view_columns(int width, const StereoParams& stereo);

/// Obstacle fan of one stereo result: obstacle_distance_from_depth on stereo_fan_depth(r, rig)
/// with the rectified left camera of `rig`, the result's ground plane (when fitted) as
/// `p.ground`, and for a result matched from a pair (r.rectified_right set) `p.view_columns` =
/// stereo_view_columns(W, stereo); a given disparity or depth image counts as measured
/// everywhere. Other fields of `p` are used as given. Throws as obstacle_distance_from_depth.
ObstacleDistance obstacle_distance_from_stereo(const StereoResult& r, const RectifiedStereo& rig,
                                               const StereoParams& stereo,
                                               ObstacleDistanceParams p);

}  // namespace uav
