// Obstacles of one distance band: regions of the cleaned band mask, split by depth layer,
// fragments of one layer merged, small regions dropped.
#pragma once
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "stereo/ground_plane.hpp"
#include "uav/stereo_detector.hpp"

namespace uav::stereo {

/// Settings of the obstacle extraction (from StereoParams).
struct BandObstacleParams {
  double band_m = 2.0;
  double min_area_px = 300;
  /// A part must also cover this much at its median depth, m^2 (area_px z^2 / (fx fy)); 0 =
  /// only min_area_px, which holds at the band's far edge and lets a nearer sliver through.
  /// A part the view cuts on two opposite sides (touching its top and bottom, or its left and
  /// right border) is larger than it shows and needs only min_area_px, and min_cut_width_m
  /// across the cut (its box's width when cut at the top and bottom, its height when cut at
  /// the left and right, at its median depth).
  double min_area_m2 = 0;
  /// 3 cm: a sliver of a matcher's edge spanning the image's height (1.7 cm wide at 0.55 m,
  /// bench/README.md sessions 14 and 15) is no obstacle of its own; a pole 3.5 cm thick is
  /// (the rendered scenes' poles and frame bars are 10 cm or more).
  double min_cut_width_m = 0.03;
  double split_ratio = 0.15;  ///< depth modes farther apart than this (relative) split
  /// Same-layer fragments closer than this (metric) merge; farther apart, when something
  /// nearer covers the space between them and their depths agree within split_ratio / 2.
  double merge_gap_m = 0.15;
  /// Surfaces whose depths lie within this fraction of the band's far edge, on both sides,
  /// are judged whole (edge_surfaces.hpp; BandParams::edge_noise_multiple). 0 = off.
  double edge_tolerance = 0;
};

/// Minimum pixel area of an obstacle of `area_m2` at distance `z_m`: area * fx * fy / z^2.
inline double min_area_px_at(double area_m2, const Pinhole& cam, double z_m) {
  return area_m2 * cam.fx * cam.fy / (z_m * z_m);
}

/// Obstacles in `mask` (CV_8UC1, 255 = obstacle) using `depth` (CV_32FC1 m, 0 = invalid,
/// ground already removed). `full_depth` is the whole depth map (any distance): parts of one
/// obstacle separated by a nearer occluder are merged. `kept` receives the mask of the
/// reported obstacles only.
///
/// `surfaces` (CV_32SC1, optional) labels the depth-continuous surfaces of the whole frame
/// (surface_labels): two parts of one layer whose pixels lie mostly on the same surface are
/// one obstacle cut by the band's edge or by matching noise, and merge when their boxes are
/// near (within three merge gaps).
std::vector<StereoObstacle> band_obstacles(const cv::Mat& mask, const cv::Mat& depth,
                                           const cv::Mat& full_depth, const Pinhole& cam,
                                           const BandObstacleParams& p, cv::Mat& kept,
                                           const cv::Mat& surfaces = cv::Mat());

/// band_obstacles for several bands of the same depths at once: out[b] and kept[b] are what
/// band_obstacles(masks[b], depth, full_depth, cam, params[b], kept[b], surfaces) gives. The
/// bands' regions are spread over the thread pool together (a far band holds most of the
/// work), then each band's parts are merged on its own, one task per band; `then(b, out[b],
/// kept[b])`, when given, runs in band b's task as soon as they are ready (a band's next
/// stage starts without waiting for the others; it may move the obstacles out).
std::vector<std::vector<StereoObstacle>> band_obstacles_of_bands(
    const std::vector<cv::Mat>& masks, const std::vector<BandObstacleParams>& params,
    const cv::Mat& depth, const cv::Mat& full_depth, const Pinhole& cam, std::vector<cv::Mat>& kept,
    const cv::Mat& surfaces = cv::Mat(),
    const std::function<void(int, std::vector<StereoObstacle>&, const cv::Mat&)>& then = {});

/// Depth-continuous surfaces of a depth map (CV_32FC1 m, 0 = invalid, ground removed), at
/// any distance: 4-neighbours join when their depths differ by at most `step` (relative).
/// CV_32SC1 labels 1.., 0 where there is no depth.
cv::Mat surface_labels(const cv::Mat& depth, double step = 0.04);

/// Depth ranges [lo, hi) that split a set of depths into layers: modes of the log-depth
/// histogram separated by more than `split_ratio` with a clear valley between them.
std::vector<std::pair<double, double>> depth_layers(std::vector<float> depths, double split_ratio);

}  // namespace uav::stereo
