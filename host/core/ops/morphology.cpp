// morphology entry point: validate -> OpenCL launcher -> fallback.
#include "uav/morphology.hpp"

#include "fallback/morphology.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

void morphology(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const MorphParams& p) {
  constexpr const char* op = "morphology";
  ops::require_image(op, "src", src, {CV_8UC1});
  ops::require_range(op, "op", int(p.op), int(MorphOp::Erode), int(MorphOp::Close));
  ops::require_range(op, "ksize", p.ksize, 1, 15);
  ops::prepare_output(op, src, dst, src.rows, src.cols, CV_8UC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::morphology(rt, src, dst, p);
#else
        return false;
#endif
      },
      [&] { fallback::morphology(src, dst, p); });
}

}  // namespace uav
