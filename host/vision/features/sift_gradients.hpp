// Gradient magnitude and orientation images of a Gaussian level (SIFT orientation/descriptor).
#pragma once
#include <opencv2/core.hpp>

namespace uav::features {

/// m(x, y) = sqrt(dx^2 + dy^2) and theta(x, y) = atan2(dy, dx) in [0, 2 pi) (y down), with
/// central differences dx = L(x+1, y) - L(x-1, y), dy = L(x, y+1) - L(x, y-1) and the border
/// replicated. theta comes from a polynomial arctangent (error < 1.2e-5 rad). `mag` and `ori`
/// are (re)allocated as CV_32F of level's size.
void sift_gradients(const cv::Mat& level, cv::Mat& mag, cv::Mat& ori);

}  // namespace uav::features
