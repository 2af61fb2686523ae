// Disparity (16-bit fixed point, x16) to metric depth for a rectified stereo pair.
#pragma once
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// Rectified stereo geometry and the disparity search's lower end.
struct DepthParams {
  float focal_px = 0;     ///< rectified focal length f, pixels (> 0)
  float baseline_m = 0;   ///< baseline B between the optical centres, metres (> 0)
  int min_disparity = 0;  ///< the matcher's minimum disparity, pixels: marks the invalid value
};

/// Depth along the optical axis (the rectified left camera's z, metres) from a disparity map
/// in the OpenCV/DJI convention: CV_16SC1 holding disparity x 16, and the invalid value
/// (min_disparity - 1) * 16.
///
///   z(x, y) = (f * B) / (d / 16)   where d = disp16(x, y) > 0 and d != (min_disparity - 1) * 16
///   z(x, y) = 0                     otherwise (invalid, zero or negative disparity)
///
/// f * B is rounded to float first and the quotient computed as (16 f B) / d, the same value
/// because scaling by 16 is exact.
///
/// Exactness across devices (a design decision): the band masks, boxes and obstacle
/// distances downstream compare this depth with thresholds, so every backend must give the
/// same float, bit for bit. The quotient is the correctly rounded IEEE 754 single-precision
/// division on every backend: the fallback divides in C++ floats; the OpenCL program is built
/// with -cl-fp32-correctly-rounded-divide-sqrt (OpenCL 1.2 otherwise allows 2.5 ulp), and
/// only on a device whose CL_DEVICE_SINGLE_FP_CONFIG has CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT;
/// on any other device the op runs on the fallback (a strict runtime reports it). Products
/// and sums in the kernels are correctly rounded by OpenCL itself, and FP_CONTRACT is off
/// (kernels/common.cl), so no multiply-add is fused on one device and not on another.
/// `disp16` may be an ROI; `depth` is (re)allocated as CV_32FC1 of its size.
/// Throws Error{InvalidArgument} for an empty image or another type, a focal length or
/// baseline that is not finite and positive, or min_disparity outside [-2047, 2048] (where
/// the invalid value would not fit 16 bits).
void disparity_to_depth(Runtime& rt, const cv::Mat& disp16, cv::Mat& depth, const DepthParams& p);

}  // namespace uav
