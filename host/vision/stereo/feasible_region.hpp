// Feasible regions of one band: where the UAV's centre can pass at the band distance.
#pragma once
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "stereo/ground_plane.hpp"
#include "uav/stereo_detector.hpp"

namespace uav::stereo {

/// Pixels of clearance a UAV of `diameter_m` with `margin_m` needs at distance `band_m`.
inline double clearance_px(const Pinhole& cam, double diameter_m, double margin_m, double band_m) {
  return cam.fx * (0.5 * diameter_m + margin_m) / band_m;
}

/// Free regions: pixels farther than `clearance` (Euclidean) from any obstacle pixel of
/// `obstacles` (CV_8UC1, 255 = obstacle) and from the image border (beyond the view is
/// unknown). Each region reports its bbox, the pixel of largest clearance as its centre, the
/// direction of that pixel and the bbox's metric size at `band_m`. `steer` receives the free
/// pixel nearest the principal point (as a direction), nullopt when nothing is free.
std::vector<FeasibleRegion> feasible_regions(const cv::Mat& obstacles, const Pinhole& cam,
                                             double clearance, double band_m,
                                             std::optional<cv::Vec2d>& steer);

/// Azimuth (right +) and elevation (up +) of pixel (u, v), degrees.
cv::Vec2d direction_deg(const Pinhole& cam, double u, double v);

}  // namespace uav::stereo
