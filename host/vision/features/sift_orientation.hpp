// SIFT keypoint orientations: the 36-bin gradient histogram and its peaks (Lowe 2004, 5).
#pragma once
#include <opencv2/core.hpp>

namespace uav::features {

/// Bins of the orientation histogram.
constexpr int kSiftOrientationBins = 36;

/// Orientations of a keypoint at (x, y) (octave pixels) of scale `sigma` (octave pixels), from
/// the gradient images `mag`, `ori` (sift_gradients) of its Gaussian level: writes up to
/// kSiftOrientationBins angles (radians in [0, 2 pi)) to `angles`, the highest peak first
/// then the others in bin order, and returns how many. 0 when the window holds no gradient.
/// Samples outside the image are left out.
int sift_orientations(const cv::Mat& mag, const cv::Mat& ori, float x, float y, float sigma,
                      float* angles);

}  // namespace uav::features
