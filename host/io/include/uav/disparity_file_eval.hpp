// Scoring a disparity map against ground truth (Middlebury-style bad-N and density), from
// in-memory maps or from files.
#pragma once
#include <opencv2/core.hpp>
#include <string>

namespace uav {

/// Scores of an estimated disparity map against ground truth. Pixels scored: GT valid
/// (> 0 and finite) and x >= left_border. "Estimated": estimate > 0 and finite there.
struct DisparityFileScore {
  long long gt_pixels = 0;         ///< pixels with valid GT (outside the left border)
  long long estimated_pixels = 0;  ///< of those, pixels with a valid estimate
  double density = 0;              ///< estimated_pixels / gt_pixels (0 when gt_pixels == 0)
  double bad1 = 0;                 ///< fraction of estimated pixels with |d - gt| > 1 px
  double bad2 = 0;                 ///< fraction of estimated pixels with |d - gt| > 2 px
  double mean_abs_error = 0;       ///< mean |d - gt| over estimated pixels, px
};

/// Scores CV_32FC1 maps (pixels, 0 = invalid) of the same size. Throws
/// Error{InvalidArgument} for a type or size mismatch or a negative left_border.
DisparityFileScore evaluate_disparity_maps(const cv::Mat& disparity, const cv::Mat& gt,
                                           int left_border = 0);

/// Reads both files with read_disparity_image (`disparity`: PFM, or 16-bit PNG x16; `gt`:
/// PFM or PNG divided by gt_scale, 0 = the default for its type) and scores them. Errors name
/// the files.
DisparityFileScore evaluate_disparity_file(const std::string& disparity_path,
                                           const std::string& gt_path, double gt_scale = 0,
                                           int left_border = 0);

}  // namespace uav
