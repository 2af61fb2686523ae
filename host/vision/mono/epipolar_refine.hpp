// Sub-pixel refinement of two-view matches along the epipolar line of the known motion, with
// a photometric (zero-mean normalised cross-correlation) consistency check.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::mono {

/// Parameters of refine_along_epipolar.
struct EpipolarRefineParams {
  int radius = 6;          ///< window (2 radius + 1)^2 pixels, level-0 pixels, 1..31
  double search_px = 4.0;  ///< scan of +-search_px along the line around the start position
  double min_zncc = 0.8;   ///< correlation below this: the match is rejected
  double min_sd = 2.0;     ///< template grey-level sd below this: too flat, kept unrefined
  int iterations = 8;      ///< Gauss-Newton steps after the scan
};

/// For each correspondence a[i] (PREV) <-> b[i] (CUR), with scale[i] the size in CUR of a PREV
/// pixel there (z_prev / z_cur of the point for a surface facing the camera; empty = all 1):
/// moves b[i] onto the epipolar line l = F (a, 1) (x_cur^T F x_prev = 0), then to the position
/// s along the line where the CUR window (samples spaced scale[i]) best matches the PREV window
/// around a[i]: a ZNCC scan at 1 px steps from the start towards higher correlation, to the
/// nearest local maximum within +-search_px, the vertex of the parabola through it and its
/// neighbours, then Gauss-Newton on the zero-mean, gain-compensated SSD with the gradient
/// along the line (central differences +-0.5 px, taken again after each move of over 0.25 px).
/// Windows are bilinear samples (border replicate) of `prev` and `cur` (CV_32FC1 grey levels).
/// Returns, per match, whether it is kept: false when the final ZNCC is below min_zncc or the
/// refinement left the scan range. Matches whose PREV window is flat (sd < min_sd) keep their
/// position (projected onto the line) and are kept. The matches are refined independently, in
/// tasks on up to util::thread_budget() threads: the result does not depend on their number.
std::vector<bool> refine_along_epipolar(const cv::Mat& prev, const cv::Mat& cur,
                                        const cv::Matx33f& F, const std::vector<cv::Point2f>& a,
                                        std::vector<cv::Point2f>& b,
                                        const std::vector<float>& scale,
                                        const EpipolarRefineParams& p);

}  // namespace uav::mono
