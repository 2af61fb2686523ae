// remap entry point: validate -> OpenCL launcher -> fallback.
#include "uav/remap.hpp"

#include "fallback/remap.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void remap_bilinear(Runtime& rt, const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y,
                    cv::Mat& dst) {
  constexpr const char* op = "remap";
  ops::require_image(op, "src", src, {CV_8UC1});
  ops::require_image(op, "map_x", map_x, {CV_32FC1});
  ops::require_image(op, "map_y", map_y, {CV_32FC1});
  ops::require_same_size(op, "map_x", map_x, "map_y", map_y);
  ops::prepare_output(op, map_x, dst, map_x.rows, map_x.cols, CV_8UC1);
  ops::prepare_output(op, map_y, dst, map_x.rows, map_x.cols, CV_8UC1);
  ops::prepare_output(op, src, dst, map_x.rows, map_x.cols, CV_8UC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::remap_bilinear(rt, src, map_x, map_y, dst);
#else
        return false;
#endif
      },
      [&] { fallback::remap_bilinear(src, map_x, map_y, dst); });
}

}  // namespace uav
