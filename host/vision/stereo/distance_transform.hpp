// The exact Euclidean distance transform (squared distances of sampled parabolas' lower
// envelope, Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", Theory of
// Computing 8, 2012), on the calling thread: cv::distanceTransform hands its rows to OpenCV's
// own thread pool, which then competes with the library's for the same cores.
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

/// For each pixel of `mask` (CV_8UC1), its Euclidean distance to the nearest zero pixel
/// (CV_32FC1, the square root of an exact integer squared distance), as
/// cv::distanceTransform(mask, dist, DIST_L2, DIST_MASK_PRECISE) gives it. `mask` must hold at
/// least one zero pixel.
void distance_to_zero(const cv::Mat& mask, cv::Mat& dist);

}  // namespace uav::stereo
