// OpenCL launcher of kernels/sgm_disparity.cl: census of both images, one aggregate launch per
// path direction (each adds its L_r to the sum volume), select, then the left-right check and
// the 3x3 median when asked for.
#include <string>

#include "cl/launch.hpp"
#include "cl/launchers.hpp"

namespace uav::cl_launch {

bool sgm_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p) {
  return cl_detail::guarded("sgm_disparity", [&] {
    cl_detail::Launch l(rt, "sgm_disparity");
    const int vec = l.vector_width();
    const int w = left.cols, h = left.rows;
    const int dp = int(cl_detail::round_up(std::size_t(p.num_disparities), std::size_t(vec)));
    const std::string opts = "-DVEC=" + std::to_string(vec) + " -DDP=" + std::to_string(dp) +
                             " -DCW=" + std::to_string(p.census_width) +
                             " -DCH=" + std::to_string(p.census_height) +
                             " -DDISP=" + std::to_string(p.num_disparities) +
                             " -DMINDISP=" + std::to_string(p.min_disparity);
    const std::vector<const kernels::KernelSource*> src{&kernels::common, &kernels::sgm_disparity};
    const std::size_t n = std::size_t(w) * h;
    cl::Buffer il = l.upload(left), ir = l.upload(right);
    cl::Buffer cl_codes = l.alloc(n * sizeof(cl_ulong)), cr_codes = l.alloc(n * sizeof(cl_ulong));
    cl::Kernel kc = l.kernel(src, opts, "sgm_disparity_census");
    const cl::NDRange image(cl_detail::round_up(w, 16), cl_detail::round_up(h, 4));
    cl_detail::set_args(kc, il, w, h, cl_codes);
    l.run(kc, image, cl::NDRange(16, 4));
    cl_detail::set_args(kc, ir, w, h, cr_codes);
    l.run(kc, image, cl::NDRange(16, 4));

    cl::Buffer sums = l.alloc(n * dp * sizeof(cl_ushort));
    cl::Kernel ka = l.kernel(src, opts, "sgm_disparity_aggregate");
    static const int kDirs[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                    {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
    for (int i = 0; i < p.paths; ++i) {
      const int dx = kDirs[i][0], dy = kDirs[i][1];
      const int lines = dx == 0 ? w : dy == 0 ? h : w + h - 1;
      cl_detail::set_args(ka, cl_codes, cr_codes, il, w, h, dx, dy, lines, p.p1, p.p2, p.p2_edge,
                          i == 0 ? 1 : 0, sums);
      l.run(ka, cl::NDRange(cl_detail::round_up(lines, 8)), cl::NDRange(8));
    }

    cl::Buffer raw = l.alloc(n * sizeof(cl_short)), best = l.alloc(n * sizeof(cl_int));
    cl::Kernel ks = l.kernel(src, opts, "sgm_disparity_select");
    cl_detail::set_args(ks, sums, w, h, p.uniqueness_ratio, p.subpixel ? 1 : 0, raw, best);
    l.run(ks, image, cl::NDRange(16, 4));
    if (p.lr_max_diff >= 0) {
      cl::Buffer right_lane = l.alloc(n * sizeof(cl_int));
      cl::Kernel kr = l.kernel(src, opts, "sgm_disparity_right");
      cl_detail::set_args(kr, sums, w, h, right_lane);
      l.run(kr, image, cl::NDRange(16, 4));
      cl::Kernel kl = l.kernel(src, opts, "sgm_disparity_lr");
      cl_detail::set_args(kl, best, right_lane, w, h, p.lr_max_diff, raw);
      l.run(kl, image, cl::NDRange(16, 4));
    }
    if (!p.median) {
      l.download(raw, disparity);
      return true;
    }
    cl::Buffer out = l.alloc(n * sizeof(cl_short), CL_MEM_WRITE_ONLY);
    cl::Kernel km = l.kernel(src, opts, "sgm_disparity_median");
    cl_detail::set_args(km, raw, w, h, out);
    l.run(km, image, cl::NDRange(16, 4));
    l.download(out, disparity);
    return true;
  });
}

}  // namespace uav::cl_launch
