// OpenCL launcher of kernels/box_filter.cl (rows stage into a device buffer, then cols).
#include "cl/launch.hpp"
#include "cl/launchers.hpp"

namespace uav::cl_launch {

bool box_filter(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const BoxFilterParams& p) {
  return cl_detail::guarded("box_filter", [&] {
    cl_detail::Launch l(rt, "box_filter");
    const bool u8 = src.depth() == CV_8U;
    const int vec = l.vector_width();
    const std::string opts =
        std::string(u8 ? "-DT=uchar -DACC=ushort -DIS_U8=1" : "-DT=float -DACC=float -DIS_U8=0") +
        " -DVEC=" + std::to_string(vec);
    const int w = src.cols, h = src.rows, r = (p.ksize - 1) / 2;
    cl::Buffer in = l.upload(src);
    cl::Buffer rows = l.alloc(std::size_t(w) * h * (u8 ? 2 : 4));
    cl::Buffer out = l.alloc(src.total() * src.elemSize(), CL_MEM_WRITE_ONLY);
    cl::Kernel kr = l.kernel({&kernels::common, &kernels::box_filter}, opts, "box_filter_rows");
    cl_detail::set_args(kr, in, w, rows, w, h, r);  // upload() packs rows densely
    l.run(kr, cl::NDRange((w + vec - 1) / vec, h));
    cl::Kernel kc = l.kernel({&kernels::common, &kernels::box_filter}, opts, "box_filter_cols");
    cl_detail::set_args(kc, rows, out, w, h, r, 1.0f / float(p.ksize * p.ksize));
    l.run(kc, cl::NDRange((w + vec - 1) / vec, h));
    l.download(out, dst);
    return true;
  });
}

}  // namespace uav::cl_launch
