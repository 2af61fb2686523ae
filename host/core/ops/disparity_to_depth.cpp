// disparity_to_depth entry point: validate -> OpenCL launcher -> fallback.
#include "uav/depth.hpp"

#include "fallback/disparity_to_depth.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void disparity_to_depth(Runtime& rt, const cv::Mat& disp16, cv::Mat& depth, const DepthParams& p) {
  constexpr const char* op = "disparity_to_depth";
  ops::require_image(op, "disp16", disp16, {CV_16SC1});
  ops::require_positive(op, "focal_px", p.focal_px);
  ops::require_positive(op, "baseline_m", p.baseline_m);
  ops::require_positive(op, "16 * focal_px * baseline_m", 16.0f * (p.focal_px * p.baseline_m));
  ops::require_range(op, "min_disparity", p.min_disparity, -2047, 2048);
  ops::prepare_output(op, disp16, depth, disp16.rows, disp16.cols, CV_32FC1);
  const float fb16 = 16.0f * (p.focal_px * p.baseline_m);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::disparity_to_depth(rt, disp16, depth, p);
#else
        return false;
#endif
      },
      [&] { fallback::disparity_to_depth(disp16, depth, fb16, (p.min_disparity - 1) * 16); });
}

}  // namespace uav
