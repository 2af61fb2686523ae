// CPU twin of kernels/disparity_to_depth.cl.
#pragma once
#include <opencv2/core.hpp>

namespace uav::fallback {

/// Same contract and arithmetic as uav::disparity_to_depth (uav/depth.hpp), given
/// fb16 = 16 * (float)(f * B) and the invalid value; `depth` is allocated by the caller.
void disparity_to_depth(const cv::Mat& disp16, cv::Mat& depth, float fb16, int invalid);

}  // namespace uav::fallback
