// CPU twin of kernels/box_filter.cl.
#pragma once
#include <opencv2/core.hpp>

namespace uav::fallback {

/// Same contract and arithmetic as uav::box_filter (see uav/box_filter.hpp);
/// `dst` is allocated by the caller to src's size and type.
void box_filter(const cv::Mat& src, cv::Mat& dst, int ksize);

}  // namespace uav::fallback
