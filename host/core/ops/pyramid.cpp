// sift_scale_space and mops_pyramid entry points: validate -> OpenCL launcher -> fallback.
#include "uav/pyramid.hpp"

#include <sstream>

#include "fallback/pyramid.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#include "uav/error.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void sift_scale_space(Runtime& rt, const cv::Mat& src, ScaleSpace& out,
                      const SiftScaleSpaceParams& p) {
  constexpr const char* op = "sift_scale_space";
  ops::require_image(op, "src", src, {CV_8UC1, CV_32FC1});
  ops::require_range(op, "intervals", p.intervals, 1, 10);
  ops::require_range(op, "sigma", p.sigma, 1e-9, 100);
  ops::require_range(op, "assumed_blur", p.assumed_blur, 0, 100);
  ops::require_range(op, "octaves", p.octaves, 0, 16);
  const double b = p.assumed_blur * (p.upsample ? 2 : 1);
  if (!(p.sigma > b)) {
    std::ostringstream s;
    s << op << ": sigma = " << p.sigma << " must exceed the assumed blur " << b
      << (p.upsample ? " (2 * assumed_blur, upsampled)" : " (assumed_blur)");
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::sift_scale_space(rt, src, out, p);
#else
        return false;
#endif
      },
      [&] { fallback::sift_scale_space(src, out, p); });
}

void mops_pyramid(Runtime& rt, const cv::Mat& src, std::vector<cv::Mat>& levels,
                  const MopsPyramidParams& p) {
  constexpr const char* op = "mops_pyramid";
  ops::require_image(op, "src", src, {CV_8UC1, CV_32FC1});
  ops::require_range(op, "sigma_p", p.sigma_p, 1e-9, 100);
  ops::require_range(op, "levels", p.levels, 1, 16);
  ops::require_range(op, "min_size", p.min_size, 1, 1 << 20);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::mops_pyramid(rt, src, levels, p);
#else
        return false;
#endif
      },
      [&] { fallback::mops_pyramid(src, levels, p); });
}

}  // namespace uav
