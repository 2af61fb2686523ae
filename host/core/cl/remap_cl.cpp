// OpenCL launcher of kernels/remap.cl (one work-item per VEC output pixels of a row).
#include "cl/launch.hpp"
#include "cl/launchers.hpp"

namespace uav::cl_launch {

bool remap_bilinear(Runtime& rt, const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y,
                    cv::Mat& dst) {
  return cl_detail::guarded("remap", [&] {
    cl_detail::Launch l(rt, "remap");
    const int vec = l.vector_width(), w = dst.cols, h = dst.rows;
    cl::Buffer in = l.upload(src), mx = l.upload(map_x), my = l.upload(map_y);
    cl::Buffer out = l.alloc(dst.total(), CL_MEM_WRITE_ONLY);
    const bool cpu = l.device_type() == "CPU";
    cl::Kernel k = l.kernel({&kernels::common, &kernels::remap},
                            "-DVEC=" + std::to_string(vec) + " -DUNALIGNED=" + (cpu ? "1" : "0"),
                            "remap_bilinear");
    cl_detail::set_args(k, in, src.cols, src.rows, mx, my, out, w, h);
    // A fixed work-group shape on CPU devices: PoCL compiles one variant, not one per size.
    l.run(k, cl::NDRange((w + vec - 1) / vec, h), cpu ? cl::NDRange(4, 4) : cl::NullRange);
    l.download(out, dst);
    return true;
  });
}

}  // namespace uav::cl_launch
