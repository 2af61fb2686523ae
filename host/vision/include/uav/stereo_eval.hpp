// Scoring a disparity map against ground truth (Middlebury bad-pixel rates and density).
#pragma once
#include <opencv2/core.hpp>

namespace uav {

/// Bad-pixel rates and density of a disparity map.
struct DisparityScore {
  double bad1 = 0;     ///< fraction of scored valid pixels with |d - gt| > 1 px
  double bad2 = 0;     ///< ... > 2 px
  double density = 0;  ///< valid / evaluated
  long evaluated = 0;  ///< pixels with ground truth at x >= left_border
};

/// Scores `disparity_px` (CV_32FC1, pixels; <= 0 or NaN = invalid) against `gt_px`
/// (CV_32FC1, pixels; 0 = unknown) of the same size. Evaluated pixels: gt > 0 and
/// x >= left_border (the columns where no match is possible for a search range of
/// left_border disparities). bad1 and bad2 are over the evaluated pixels that are valid
/// (0 when none is), density = valid / evaluated (0 when none is evaluated).
/// Throws Error{InvalidArgument} for other types or sizes.
DisparityScore score_disparity(const cv::Mat& disparity_px, const cv::Mat& gt_px, int left_border);

}  // namespace uav
