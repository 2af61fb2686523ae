// OpenCL launcher of kernels/threshold.cl (one pass over the dense image).
#include "cl/launch.hpp"
#include "cl/launchers.hpp"
#include "fallback/threshold.hpp"

namespace uav::cl_launch {

bool threshold(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const ThresholdParams& p) {
  return cl_detail::guarded("threshold", [&] {
    cl_detail::Launch l(rt, "threshold");
    const int vec = l.vector_width(), n = int(src.total());
    const bool u8 = src.depth() == CV_8U;
    cl::Buffer in = l.upload(src);
    cl::Buffer out = l.alloc(src.total(), CL_MEM_WRITE_ONLY);
    cl::Kernel k = l.kernel({&kernels::common, &kernels::threshold}, "-DVEC=" + std::to_string(vec),
                            u8 ? "threshold_u8" : "threshold_f32");
    if (u8) {
      const fallback::U8Range range = fallback::threshold_u8_range(p);
      cl_detail::set_args(k, in, out, n, range.lo, range.hi, int(p.max_value));
    } else {
      cl_detail::set_args(k, in, out, n, int(p.mode), p.thresh, p.lo, p.hi, int(p.max_value));
    }
    l.run(k, cl::NDRange((n + vec - 1) / vec));
    l.download(out, dst);
    return true;
  });
}

}  // namespace uav::cl_launch
