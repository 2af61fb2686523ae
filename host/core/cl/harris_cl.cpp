// OpenCL launchers of kernels/harris.cl: the response (Harris / HarmonicMean: Gaussian
// smoothing, gradients + products, 3-plane Gaussian rows, cols + response; OpenCV mode:
// Sobel + products, 3-plane box rows, cols + response) and the NMS (atomic append, host sort).
#include "cl/buffer_pool.hpp"
#include "cl/gaussian_device.hpp"
#include "cl/launchers.hpp"
#include "fallback/harris.hpp"

namespace uav::cl_launch {

namespace {
const std::vector<const kernels::KernelSource*> kSources{&kernels::common, &kernels::gaussian,
                                                         &kernels::harris};

std::vector<float> half_kernel(double sigma) {
  const std::vector<float> full = gaussian_kernel(sigma);
  return {full.begin() + full.size() / 2, full.end()};
}
}  // namespace

bool harris_response(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const HarrisParams& p) {
  return cl_detail::guarded("harris_response", [&] {
    cl_detail::Launch l(rt, "harris_response");
    const std::string opts = cl_detail::gaussian_options(l);
    const int w = src.cols, h = src.rows, vec = l.vector_width();
    const cl::NDRange grid((w + vec - 1) / vec, h), grid3((w + vec - 1) / vec, 3 * h);
    const std::size_t bytes = src.total() * sizeof(float);
    const float k = float(p.k);
    cl_detail::PooledBuffer in_lease = cl_detail::pooled_upload(l, src);
    cl_detail::PooledBuffer planes_lease(l, 3 * bytes), sums_lease(l, 3 * bytes);
    cl_detail::PooledBuffer out_lease(l, bytes), smooth_lease;
    const cl::Buffer &in = in_lease.get(), &planes = planes_lease.get(), &sums = sums_lease.get(),
                     &out = out_lease.get();
    if (p.mode == HarrisMode::OpenCV) {
      const int lo = -(p.block_size / 2), hi = p.block_size - 1 - p.block_size / 2;
      cl::Kernel ks = l.kernel(kSources, opts, "harris_response_sobel");
      cl_detail::set_args(ks, in, w, planes, w, h, 1.0f / float(4 * p.block_size));
      cl_detail::run_image_kernel(l, ks, grid);
      cl::Kernel kr = l.kernel(kSources, opts, "harris_response_box_rows");
      cl_detail::set_args(kr, planes, sums, w, 3 * h, lo, hi);
      cl_detail::run_image_kernel(l, kr, grid3);
      cl::Kernel kc = l.kernel(kSources, opts, "harris_response_box_cols");
      cl_detail::set_args(kc, sums, out, w, h, lo, hi, k);
      cl_detail::run_image_kernel(l, kc, grid);
    } else {
      const std::vector<float> half_d = half_kernel(p.sigma_d), half_i = half_kernel(p.sigma_i);
      cl::Buffer wd = cl_detail::gaussian_weights(l, half_d);
      cl::Buffer wi = cl_detail::gaussian_weights(l, half_i);
      smooth_lease = cl_detail::PooledBuffer(l, bytes);
      const cl::Buffer& smooth = smooth_lease.get();
      // `sums` is free until the integration stage: the smoothing's scratch.
      cl_detail::gaussian_blur_device(l, in, sums, smooth, w, h, 1, wd, int(half_d.size()) - 1,
                                      Border::Replicate);
      cl::Kernel kg = l.kernel(kSources, opts, "harris_response_gradients");
      cl_detail::set_args(kg, smooth, planes, w, h);
      cl_detail::run_image_kernel(l, kg, grid);
      const int r = int(half_i.size()) - 1;
      cl::Kernel kr = l.kernel(kSources, opts, "gaussian_blur_rows");
      cl_detail::set_args(kr, planes, w, sums, w, 3 * h, r, wi, 0);
      cl_detail::run_image_kernel(l, kr, grid3);
      cl::Kernel kc = l.kernel(kSources, opts, "harris_response_gauss_cols");
      cl_detail::set_args(kc, sums, out, w, h, r, wi, k,
                          p.mode == HarrisMode::HarmonicMean ? 1 : 0);
      cl_detail::run_image_kernel(l, kc, grid);
    }
    l.download(out, dst);
    return true;
  });
}

bool harris_nms(Runtime& rt, const cv::Mat& response, float threshold,
                std::vector<Corner>& corners) {
  return cl_detail::guarded("harris_nms", [&] {
    cl_detail::Launch l(rt, "harris_nms");
    const int w = response.cols, h = response.rows, vec = l.vector_width();
    // Corners are never 8-adjacent (see the tie rule), so at most one per 2x2 cell.
    const int capacity = ((w + 1) / 2) * ((h + 1) / 2);
    cl::Buffer in = l.upload(response);
    cl::Buffer count = l.alloc(sizeof(cl_int)), list = l.alloc(std::size_t(capacity) * 4);
    l.queue().enqueueFillBuffer(count, cl_int(0), 0, sizeof(cl_int));
    cl::Kernel km = l.kernel(kSources, cl_detail::gaussian_options(l), "harris_nms_mark");
    cl_detail::set_args(km, in, w, h, threshold, count, list, capacity);
    cl_detail::run_image_kernel(l, km, cl::NDRange((w + vec - 1) / vec, h));
    cl_int n = 0;
    l.queue().enqueueReadBuffer(count, CL_TRUE, 0, sizeof(cl_int), &n);
    std::vector<cl_int> idx(std::min(n, cl_int(capacity)));
    if (!idx.empty())
      l.queue().enqueueReadBuffer(list, CL_TRUE, 0, idx.size() * sizeof(cl_int), idx.data());
    corners.clear();
    corners.reserve(idx.size());
    for (cl_int i : idx)
      corners.push_back({float(i % w), float(i / w), response.at<float>(i / w, i % w)});
    fallback::sort_corners(corners);
    return true;
  });
}

}  // namespace uav::cl_launch
