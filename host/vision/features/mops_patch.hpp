// MOPS per-point steps: sub-pixel peak, orientation, and the bias/gain-normalised patch.
#pragma once
#include <opencv2/core.hpp>

namespace uav::features {

/// Maximum of the 2-D quadratic through the 3 x 3 values of `strength` (CV_32F) around the
/// pixel (x, y), which must be at least 1 px inside: the offset -H^-1 g added to (x, y), or
/// (x, y) itself when H is not negative definite or the offset exceeds 1 px in x or y.
cv::Point2f mops_subpixel_peak(const cv::Mat& strength, int x, int y);

/// Bilinear value of `img` (CV_32F) at (x, y), border replicate.
float bilinear_replicate(const cv::Mat& img, float x, float y);

/// atan2(gy, gx) in [0, 2 pi) of the gradient of `level` (CV_32F) blurred by a Gaussian of
/// sigma_o, at p: the central-difference gradient (border replicate) weighted by
/// exp(-|q - p|^2 / (2 sigma_o^2)) over |q - p| <= ceil(4 sigma_o) in x and y (the blur
/// evaluated at p only). 0 when the gradient vanishes.
float mops_orientation(const cv::Mat& level, cv::Point2f p, double sigma_o);

/// The 8 x 8 descriptor at p with orientation `theta` (radians) sampled bilinearly from
/// `blurred` (CV_32F, border replicate) with spacing `spacing`, normalised to mean 0 and
/// population sd 1 (see uav/mops.hpp). Returns false (out untouched beyond scratch)
/// when the patch's sd is below `min_sd`.
bool mops_descriptor(const cv::Mat& blurred, cv::Point2f p, float theta, float spacing,
                     float min_sd, float* out);

}  // namespace uav::features
