// threshold entry point: validate -> OpenCL launcher -> fallback.
#include "uav/threshold.hpp"

#include "fallback/threshold.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void threshold(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const ThresholdParams& p) {
  constexpr const char* op = "threshold";
  ops::require_image(op, "src", src, {CV_8UC1, CV_32FC1});
  ops::require_range(op, "mode", int(p.mode), int(ThresholdMode::Binary),
                     int(ThresholdMode::ValidCloser));
  if (p.mode == ThresholdMode::Band) {
    ops::require_finite(op, "lo", p.lo);
    ops::require_finite(op, "hi", p.hi);
  } else {
    ops::require_finite(op, "thresh", p.thresh);
  }
  ops::prepare_output(op, src, dst, src.rows, src.cols, CV_8UC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::threshold(rt, src, dst, p);
#else
        return false;
#endif
      },
      [&] { fallback::threshold(src, dst, p); });
}

}  // namespace uav
