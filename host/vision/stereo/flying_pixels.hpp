// Flying pixels: depths whose inverse differs from a valid 4-neighbour's by more than a ratio
// of their own (the 3-D points leave them out).
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

/// For each pixel u of row v of `depth` (CV_32FC1, metres): flags[u] = 1 when some valid
/// (> 0) 4-neighbour inside the image has |z / z_n - 1| > ratio, else 0 (also when ratio <= 0).
/// `flags` holds depth.cols bytes. Flags of invalid depths are meaningless.
void flying_pixels_of_row(const cv::Mat& depth, int v, float ratio, std::uint8_t* flags);

}  // namespace uav::stereo
