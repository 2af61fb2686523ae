// CPU twin of kernels/remap.cl.
#pragma once
#include <opencv2/core.hpp>

namespace uav::fallback {

/// Same contract and arithmetic as uav::remap_bilinear (see uav/remap.hpp); `dst`
/// is allocated by the caller to the maps' size, CV_8UC1. Rows are split over threads.
void remap_bilinear(const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y, cv::Mat& dst);

}  // namespace uav::fallback
