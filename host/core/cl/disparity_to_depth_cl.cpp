// OpenCL launcher of kernels/disparity_to_depth.cl (one pass over the dense image). The
// quotient must equal the fallback's bit for bit (band masks and boxes are decided on it), so
// the program is built with -cl-fp32-correctly-rounded-divide-sqrt; a device that cannot
// divide correctly rounded (CL_DEVICE_SINGLE_FP_CONFIG) is unsupported: the op runs on the
// fallback there (a strict runtime reports it).
#include "cl/launch.hpp"
#include "cl/launchers.hpp"

namespace uav::cl_launch {

bool disparity_to_depth(Runtime& rt, const cv::Mat& disp16, cv::Mat& depth, const DepthParams& p) {
  return cl_detail::guarded("disparity_to_depth", [&] {
    cl_detail::Launch l(rt, "disparity_to_depth");
    if (!l.correctly_rounded_divide()) return false;
    const int vec = l.vector_width();
    const int n = int(disp16.total());
    const float fb16 = 16.0f * (p.focal_px * p.baseline_m);
    cl::Buffer in = l.upload(disp16);
    cl::Buffer out = l.alloc(disp16.total() * sizeof(float), CL_MEM_WRITE_ONLY);
    cl::Kernel k =
        l.kernel({&kernels::common, &kernels::disparity_to_depth},
                 "-DVEC=" + std::to_string(vec) + " -cl-fp32-correctly-rounded-divide-sqrt",
                 "disparity_to_depth_apply");
    cl_detail::set_args(k, in, out, n, fb16, (p.min_disparity - 1) * 16);
    l.run(k, cl::NDRange((n + vec - 1) / vec));
    l.download(out, depth);
    return true;
  });
}

}  // namespace uav::cl_launch
