// CPU twin of kernels/threshold.cl.
#pragma once
#include <opencv2/core.hpp>

#include "uav/threshold.hpp"

namespace uav::fallback {

/// The u8 values that pass the test of `p`, as an inclusive range lo..hi (no value passes
/// when lo > hi; that case is always returned as lo = 1, hi = 0). Both backends use it.
struct U8Range {
  int lo, hi;
};
U8Range threshold_u8_range(const ThresholdParams& p);

/// Same contract and arithmetic as uav::threshold (see uav/threshold.hpp); `dst` is
/// allocated by the caller as CV_8UC1 of src's size.
void threshold(const cv::Mat& src, cv::Mat& dst, const ThresholdParams& p);

}  // namespace uav::fallback
