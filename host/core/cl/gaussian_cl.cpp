// OpenCL launcher of kernels/gaussian.cl (rows stage into a device buffer, then cols stage),
// and the device-buffer blur the other launchers share.
#include "cl/buffer_pool.hpp"
#include "cl/gaussian_device.hpp"
#include "cl/launchers.hpp"

namespace uav::cl_detail {

std::string gaussian_options(const Launch& l) {
  return "-DVEC=" + std::to_string(l.vector_width());
}

cl::Buffer gaussian_weights(Launch& l, const std::vector<float>& half) {
  return cl::Buffer(l.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                    half.size() * sizeof(float), const_cast<float*>(half.data()));
}

void run_image_kernel(Launch& l, cl::Kernel& k, const cl::NDRange& global) {
  if (l.device_type() != "CPU") {
    l.run(k, global);
    return;
  }
  l.run(k, global, global.dimensions() == 3 ? cl::NDRange(8, 1, 1) : cl::NDRange(8, 1));
}

void gaussian_blur_device(Launch& l, const cl::Buffer& src, const cl::Buffer& tmp,
                          const cl::Buffer& dst, int width, int height, int planes,
                          const cl::Buffer& wt, int r, Border b) {
  const std::string opts = gaussian_options(l);
  const int vec = l.vector_width(), border = border_code(b);
  const cl::NDRange columns((width + vec - 1) / vec, std::size_t(height) * planes);
  cl::Kernel kr = l.kernel({&kernels::common, &kernels::gaussian}, opts, "gaussian_blur_rows");
  set_args(kr, src, width, tmp, width, height * planes, r, wt, border);
  run_image_kernel(l, kr, columns);
  cl::Kernel kc = l.kernel({&kernels::common, &kernels::gaussian}, opts, "gaussian_blur_cols");
  set_args(kc, tmp, dst, width, height, r, wt, border);
  run_image_kernel(l, kc, cl::NDRange((width + vec - 1) / vec, height, planes));
}

}  // namespace uav::cl_detail

namespace uav::cl_launch {

bool gaussian_blur(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const GaussianParams& p) {
  return cl_detail::guarded("gaussian_blur", [&] {
    const std::vector<float> full = uav::gaussian_kernel(p.sigma, p.ksize);
    const std::vector<float> half(full.begin() + full.size() / 2, full.end());
    cl_detail::Launch l(rt, "gaussian_blur");
    const std::size_t bytes = src.total() * sizeof(float);
    cl_detail::PooledBuffer in = cl_detail::pooled_upload(l, src);
    cl_detail::PooledBuffer tmp(l, bytes), out(l, bytes);
    cl::Buffer wt = cl_detail::gaussian_weights(l, half);
    cl_detail::gaussian_blur_device(l, in.get(), tmp.get(), out.get(), src.cols, src.rows, 1, wt,
                                    int(half.size()) - 1, p.border);
    l.download(out.get(), dst);
    return true;
  });
}

}  // namespace uav::cl_launch
