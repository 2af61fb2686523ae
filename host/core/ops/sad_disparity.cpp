// sad_disparity entry point: validate -> OpenCL launcher -> fallback.
#include "uav/sad_disparity.hpp"

#include "fallback/sad_disparity.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void sad_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SadParams& p) {
  constexpr const char* op = "sad_disparity";
  ops::require_image(op, "left", left, {CV_8UC1});
  ops::require_image(op, "right", right, {CV_8UC1});
  ops::require_same_size(op, "left", left, "right", right);
  ops::require_range(op, "num_disparities", p.num_disparities, 1, 256);
  ops::require_range(op, "min_disparity", p.min_disparity, -1024, 1024);
  ops::require_range(op, "block_size", p.block_size, 3, 31);
  ops::require_odd(op, "block_size", p.block_size);
  ops::require_range(op, "prefilter_cap", p.prefilter_cap, 0, 63);
  ops::require_range(op, "texture_threshold", p.texture_threshold, 0, 1 << 24);
  ops::require_range(op, "uniqueness_ratio", p.uniqueness_ratio, 0, 100);
  if (p.lr_max_diff >= 0) ops::require_range(op, "lr_max_diff", p.lr_max_diff, 0, 255);
  ops::prepare_output(op, right, disparity, left.rows, left.cols, CV_16SC1);
  ops::prepare_output(op, left, disparity, left.rows, left.cols, CV_16SC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::sad_disparity(rt, left, right, disparity, p);
#else
        return false;
#endif
      },
      [&] { fallback::sad_disparity(left, right, disparity, p); });
}

cv::Range sad_valid_columns(int width, const SadParams& p) {
  const fallback::SadGeometry g = fallback::sad_geometry(width, 1, p);
  if (g.xlo > g.xhi) return cv::Range(0, 0);
  return cv::Range(g.xlo, g.xhi + 1);
}

}  // namespace uav
