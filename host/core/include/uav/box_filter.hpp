// Normalised box (mean) filter.
#pragma once
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// Box filter parameters.
struct BoxFilterParams {
  int ksize = 5;  ///< odd window side k, 1..31
};

/// Mean over a k x k window centred on each pixel, border replicate (BORDER_REPLICATE).
///
///   dst(x, y) = (1 / k^2) * sum_{|i|,|j| <= r} src(clamp(x + i), clamp(y + j)),  r = (k - 1) / 2
///
/// CV_8UC1: the integer sum S is rounded as floor(S * (1/k^2) + 0.5) in single precision
/// (identical on both backends; within one grey level of cv::boxFilter).
/// CV_32FC1: row sums first (i ascending), then column sums (j ascending), times 1/k^2.
/// An ROI is filtered as an image of its own (pixels outside it are never read, as OpenCV
/// does with BORDER_ISOLATED). `dst` is (re)allocated to src's size and type; it must not
/// alias `src`.
/// Throws Error{InvalidArgument} for an empty image, another type, or an even / out-of-range k.
void box_filter(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const BoxFilterParams& p);

}  // namespace uav
