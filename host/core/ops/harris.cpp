// harris_response and harris_nms entry points: validate -> OpenCL launcher -> fallback.
#include "uav/harris.hpp"

#include <cmath>

#include "fallback/harris.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#include "uav/error.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void harris_response(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const HarrisParams& p) {
  constexpr const char* op = "harris_response";
  ops::require_image(op, "src", src, {CV_32FC1});
  ops::require_range(op, "k", p.k, 0, 1);
  if (p.mode == HarrisMode::OpenCV) {
    ops::require_range(op, "block_size", p.block_size, 1, 31);
    if (p.aperture != 3)
      throw Error(ErrorCode::InvalidArgument, std::string(op) +
                                                  ": aperture = " + std::to_string(p.aperture) +
                                                  " is not supported (only 3)");
  } else {
    ops::require_range(op, "sigma_d", p.sigma_d, 1e-9, 100);
    ops::require_range(op, "sigma_i", p.sigma_i, 1e-9, 100);
  }
  ops::prepare_output(op, src, dst, src.rows, src.cols, CV_32FC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::harris_response(rt, src, dst, p);
#else
        return false;
#endif
      },
      [&] { fallback::harris_response(src, dst, p); });
}

std::vector<Corner> harris_nms(Runtime& rt, const cv::Mat& response, float threshold) {
  constexpr const char* op = "harris_nms";
  ops::require_image(op, "response", response, {CV_32FC1});
  if (std::isnan(threshold))
    throw Error(ErrorCode::InvalidArgument, std::string(op) + ": threshold is NaN");
  std::vector<Corner> corners;
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::harris_nms(rt, response, threshold, corners);
#else
        return false;
#endif
      },
      [&] { corners = fallback::harris_nms(response, threshold); });
  return corners;
}

}  // namespace uav
