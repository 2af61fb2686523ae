// Bilinear remapping of an image through per-pixel coordinate maps (rectification, undistortion).
#pragma once
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// dst(x, y) = src sampled bilinearly at (map_x(x, y), map_y(x, y)), source pixel centres at
/// integer coordinates, border constant 0 (as cv::remap with INTER_LINEAR, BORDER_CONSTANT, 0).
///
/// Fixed point, 5 fractional bits (OpenCV's INTER_BITS): X = rint(32 map_x) (round half to
/// even), x0 = floor(X / 32), a = X - 32 x0 in 0..31; likewise Y, y0, b. With the four taps
/// p_ij = src(x0 + i, y0 + j), 0 where (x0 + i, y0 + j) lies outside src,
///
///   dst = (sum_ij w_ij p_ij + 512) >> 10,
///   w_00 = (32-a)(32-b), w_10 = a(32-b), w_01 = (32-a)b, w_11 = ab   (sum 1024),
///
/// in integers: both backends are bit-identical, and this equals OpenCV's 15-bit weights
/// (w_ij * 32) rounded the same way, so the result is within one grey level of cv::remap.
/// A coordinate that is not finite or has |32 map| >= 2^21 gives 0.
///
/// src CV_8UC1 (any stride); map_x, map_y CV_32FC1 of the output size, as
/// cv::initUndistortRectifyMap(..., CV_32FC1, ...) makes them. `dst` is (re)allocated as
/// CV_8UC1 of the maps' size; it must not alias src or a map. Throws Error{InvalidArgument}
/// naming the argument for an empty or wrong-typed image or maps of different sizes.
void remap_bilinear(Runtime& rt, const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y,
                    cv::Mat& dst);

}  // namespace uav
