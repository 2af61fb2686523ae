// Synthetic depth maps (metres, 0 = invalid) for the depth-band tests and benchmarks.
#pragma once
#include <opencv2/core.hpp>

#include "support/test_support.hpp"

namespace uav::testkit {

/// CV_32FC1 depth-like scene, deterministic in `seed`: a far-to-near ramp (8 m at the top,
/// 3 m at the bottom), boxes and discs at 1..8 m, 2 % depth noise, invalid (0) holes and
/// specks, and a few pixels exactly at 2.0 and 4.5 m (the default band limits). An ROI
/// inside a larger buffer when `s.padded`.
cv::Mat synthetic_depth(const GridSize& s, unsigned seed);

}  // namespace uav::testkit
