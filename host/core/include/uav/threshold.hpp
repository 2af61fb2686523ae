// Fixed-level threshold of a grey or depth image into a binary u8 mask.
#pragma once
#include <cstdint>
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// Which pixels become max_value (all others become 0).
enum class ThresholdMode {
  Binary,      ///< v > thresh (cv::threshold THRESH_BINARY)
  BinaryInv,   ///< v <= thresh (cv::threshold THRESH_BINARY_INV)
  Band,        ///< lo <= v < hi (half-open; cv::inRange is closed on both ends)
  ValidCloser  ///< 0 < v < thresh: valid (positive) depth closer than thresh (depth maps)
};

/// Threshold parameters; the levels are in the units of the source values (grey levels,
/// metres for depth maps).
struct ThresholdParams {
  ThresholdMode mode = ThresholdMode::Binary;
  float thresh = 0;              ///< level of Binary, BinaryInv and ValidCloser
  float lo = 0, hi = 0;          ///< Band limits, lo inclusive, hi exclusive
  std::uint8_t max_value = 255;  ///< value written where the test holds
};

/// Pointwise threshold: dst(x, y) = test(src(x, y)) ? max_value : 0, with test as listed in
/// ThresholdMode. Comparisons are exact in the source type: a u8 source compares its integer
/// value with the float level (so Binary with thresh 127.5 keeps 128..255, like cv::threshold,
/// which floors the level for u8); a f32 source compares in single precision, and NaN fails
/// every test (so NaN -> 0 in every mode, as cv::threshold does).
/// `src` CV_8UC1 or CV_32FC1 (an ROI is fine); `dst` is (re)allocated as CV_8UC1 of src's size
/// and must not alias `src`.
/// Throws Error{InvalidArgument} for an empty image, another type, or a non-finite level.
void threshold(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const ThresholdParams& p);

}  // namespace uav
