// How well the rows of a stereo pair line up: corners of the left image matched into a band of
// the right image, their vertical offsets.
#pragma once
#include <cstddef>
#include <opencv2/core.hpp>

namespace uav::testkit {

/// Median |dy| of the left-right matches, pixels, and how many there were.
struct RowAlignment {
  double median_abs_dy = 0;
  std::size_t matches = 0;
};

/// Corners of `left` (CV_8UC1, goodFeaturesToTrack) matched into `right` by normalised
/// cross-correlation of 15x15 windows over disparities 0..max_disparity and +-12 rows, kept
/// when the peak is high (>= 0.9) and unique, with a sub-pixel parabola fit in y.
RowAlignment row_alignment(const cv::Mat& left, const cv::Mat& right, int max_disparity = 110);

}  // namespace uav::testkit
