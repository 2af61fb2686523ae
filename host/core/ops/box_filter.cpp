// box_filter entry point: validate -> OpenCL launcher -> fallback.
#include "uav/box_filter.hpp"

#include "fallback/box_filter.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void box_filter(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const BoxFilterParams& p) {
  constexpr const char* op = "box_filter";
  ops::require_image(op, "src", src, {CV_8UC1, CV_32FC1});
  ops::require_range(op, "ksize", p.ksize, 1, 31);
  ops::require_odd(op, "ksize", p.ksize);
  ops::prepare_output(op, src, dst, src.rows, src.cols, src.type());
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::box_filter(rt, src, dst, p);
#else
        return false;
#endif
      },
      [&] { fallback::box_filter(src, dst, p.ksize); });
}

}  // namespace uav
