// SIFT descriptor: 4 x 4 x 8 trilinear gradient histograms, normalised (Lowe 2004, 6).
#pragma once
#include <opencv2/core.hpp>

namespace uav::features {

/// Writes the 128 floats of the descriptor of a keypoint at (x, y) (octave pixels), scale
/// `sigma` (octave pixels) and orientation `angle` (radians, atan2 with y down) to `out`,
/// from the gradient images `mag`, `ori` (sift_gradients) of its Gaussian level. Layout:
/// out[(row * 4 + col) * 8 + bin], rows along the keypoint's y axis, cols along its x axis,
/// bin k covering relative gradient angles [k, k + 1) * 45 degrees. Samples outside the image
/// are left out. The maths is in uav/sift.hpp.
void sift_descriptor(const cv::Mat& mag, const cv::Mat& ori, float x, float y, float sigma,
                     float angle, float* out);

}  // namespace uav::features
