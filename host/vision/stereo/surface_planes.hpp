// Planar surfaces of a depth map, refit: the disparity of a plane is an affine function of
// the pixel (d = a x + b y + c), so one fit over a surface's thousands of pixels knows its
// depth far better than any pixel does. Far from the rig a matcher's noise is a large share
// of the depth (0.4 px of 3 px at 4.5 m on a 6 cm, 224 px rig: 13 %), and a face standing
// just past a distance band's edge would otherwise dip into the band in patches.
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

struct SurfacePlaneParams {
  double focal_baseline = 0;  ///< fx * baseline, px m: disparity = focal_baseline / depth
  double sigma_px = 0.4;      ///< the matcher's disparity noise
  int min_pixels = 200;       ///< surfaces smaller than this are left alone
  double inlier_sigmas = 3;   ///< a pixel within this many sigma of the plane is an inlier
  double min_inliers = 0.9;   ///< share of a surface's pixels the plane must explain
  double max_rms_sigmas = 1;  ///< RMS of the inliers' residuals at most this many sigma
  /// Only where the plane's disparity is at most this many sigma (the noise at least 5 % of
  /// the disparity) is a depth replaced: nearer, each pixel is precise already, and a
  /// plane's inlier band would take in the edge of a nearer or farther object.
  double max_disparity_sigmas = 20;
};

/// Surfaces for the refit: 4-neighbours of valid `depth` (CV_32FC1 m, 0 = invalid) join when
/// their disparities (focal_baseline / depth) differ by at most `step_px`. An absolute step,
/// unlike surface_labels' relative one, keeps a far face whole under sub-pixel noise (at 3 px
/// of disparity 4 % is 0.12 px, two steps of the x16 output). Noise with sharp steps larger
/// than `step_px` splits a face instead, and each part's plane keeps its part's mean noise (a
/// matcher's noise is smooth over its window: bench/README.md). CV_32SC1 labels 1.., 0 = none.
cv::Mat plane_segments(const cv::Mat& depth, double focal_baseline, double step_px);

/// For each surface of `labels` (CV_32SC1, 1.. = surface, 0 = none: surface_labels) with at
/// least min_pixels pixels of valid `depth` (CV_32FC1 m, 0 = invalid), fits d = a x + b y + c
/// to the disparities (least squares, then again over the inliers); where the plane explains
/// the surface (shares and RMS as above), each inlier's depth becomes the plane's. A curved
/// or folded surface (a cylinder, two faces of a box meeting at a corner) fails the test and
/// keeps its depths. A surface whose disparities all lie past the max_disparity_sigmas limit
/// (plus the inlier band) could change no depth and is not fitted. Returns the number of
/// surfaces refit.
int refit_surface_planes(cv::Mat& depth, const cv::Mat& labels, const SurfacePlaneParams& p);

}  // namespace uav::stereo
