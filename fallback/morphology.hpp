// CPU twin of kernels/morphology.cl.
#pragma once
#include <opencv2/core.hpp>

#include "uav/morphology.hpp"

namespace uav::fallback {

/// Minimum over the window rows y-a..y+b, columns x-a..x+b, clipped to the image (the
/// kernel's morphology_erode); `dst` is allocated by the caller as src's size, CV_8UC1.
void morphology_erode(const cv::Mat& src, cv::Mat& dst, int a, int b);
/// Maximum over the same window (morphology_dilate).
void morphology_dilate(const cv::Mat& src, cv::Mat& dst, int a, int b);

/// Same contract as uav::morphology (uav/morphology.hpp): the stages above with
/// a = k / 2, b = k - 1 - a; open and close through a temporary image.
void morphology(const cv::Mat& src, cv::Mat& dst, const MorphParams& p);

}  // namespace uav::fallback
