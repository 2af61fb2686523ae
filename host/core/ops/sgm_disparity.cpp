// sgm_disparity entry point: validate -> OpenCL launcher -> fallback.
#include "uav/sgm_disparity.hpp"

#include "fallback/sgm_disparity.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void sgm_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p) {
  constexpr const char* op = "sgm_disparity";
  ops::require_image(op, "left", left, {CV_8UC1});
  ops::require_image(op, "right", right, {CV_8UC1});
  ops::require_same_size(op, "left", left, "right", right);
  ops::require_range(op, "num_disparities", p.num_disparities, 1, 256);
  ops::require_range(op, "min_disparity", p.min_disparity, -1024, 1024);
  ops::require_range(op, "census_width", p.census_width, 1, 15);
  ops::require_odd(op, "census_width", p.census_width);
  ops::require_range(op, "census_height", p.census_height, 1, 15);
  ops::require_odd(op, "census_height", p.census_height);
  ops::require_range(op, "census_width * census_height", p.census_width * p.census_height, 1, 65);
  ops::require_range(op, "census_threshold", p.census_threshold, 0, 255);
  if (p.paths != 4 && p.paths != 8)
    throw Error(ErrorCode::InvalidArgument,
                std::string(op) + ": paths must be 4 or 8, got " + std::to_string(p.paths));
  ops::require_range(op, "p1", p.p1, 1, 4000);
  ops::require_range(op, "p2", p.p2, p.p1, 4000);
  ops::require_range(op, "p2_edge", p.p2_edge, 0, 255);
  ops::require_range(op, "p2_edge_floor", p.p2_edge_floor, 0, p.p2);
  ops::require_range(op, "uniqueness_ratio", p.uniqueness_ratio, 0, 100);
  if (p.lr_max_diff >= 0) ops::require_range(op, "lr_max_diff", p.lr_max_diff, 0, 255);
  ops::prepare_output(op, right, disparity, left.rows, left.cols, CV_16SC1);
  ops::prepare_output(op, left, disparity, left.rows, left.cols, CV_16SC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::sgm_disparity(rt, left, right, disparity, p);
#else
        return false;
#endif
      },
      [&] { fallback::sgm_disparity(left, right, disparity, p); });
}

}  // namespace uav
