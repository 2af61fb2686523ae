// Ground plane of a forward-looking camera: RANSAC on the 3-D points of a depth map.
#pragma once
#include <opencv2/core.hpp>
#include <optional>

#include "uav/stereo_detector.hpp"

namespace uav::stereo {

/// Pinhole model of the rectified left camera.
struct Pinhole {
  double fx, fy, cx, cy;
  cv::Vec3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
};

/// Where the ground's normal is looked for: within max_tilt_deg of `up` (unit, camera frame).
struct GroundSearch {
  cv::Vec3d up{0, -1, 0};
  double max_tilt_deg = 60;
};

/// Fits n.X + d = 0 to the depth map's points nearer than 8 m (every `step`-th pixel) with
/// RANSAC, accepting only planes below the camera whose normal is within search.max_tilt_deg
/// of search.up (default: 60 degrees of the camera's -y), scored by their inliers less twice the
/// points clearly below them (more than three tolerances: the ground has next to nothing under it,
/// while a level face above it, such as a box's top, has the ground itself), each point weighted by
/// z^2 (the ground area its pixel covers: a band across a large near face is many pixels but little
/// area), then refits to the inliers by least squares. nullopt when fewer than 5 % of the sampled
/// valid points (or fewer than 50) support any such plane. Deterministic (fixed seed).
std::optional<GroundPlane> fit_ground_plane(const cv::Mat& depth, const Pinhole& cam,
                                            double tolerance_m, int step = 4,
                                            const GroundSearch& search = {});

/// Height tolerance at depth z: points within it of the plane are ground (noise grows with z).
inline double ground_tolerance_at(double tolerance_m, double z) {
  return tolerance_m + 0.02 * z;
}

/// 255 where the pixel's point lies within the tolerance of the plane (or below it).
cv::Mat ground_mask(const cv::Mat& depth, const Pinhole& cam, const GroundPlane& g,
                    double tolerance_m);

/// Gives the feet of vertical surfaces back from the ground mask. Points near the plane are
/// ground by height, so the lowest ground_tolerance_at(...) of every obstacle standing on it
/// would be cut off (a low box loses most of its face). Down each column, a ground pixel
/// whose depth lies within rel_tol of the depth of the nearest non-ground pixel above it
/// (invalid pixels between are skipped) belongs to that surface: a vertical face keeps its
/// depth down the column, while the ground's depth falls row by row (by z^2 / (f h) per row,
/// so only a few rows of ground next to the contact line follow the face). The chain stops
/// at the first ground pixel that does not match. `mask` is CV_8UC1 (255 = ground), in place.
void reclaim_vertical_faces(const cv::Mat& depth, cv::Mat& mask, double rel_tol = 0.03);

}  // namespace uav::stereo
