// OpenCL launcher of kernels/sad_disparity.cl: prefilter both images into device buffers,
// then the match stage in the bands layout (CPU devices: one work-item per band of rows) or
// the columns layout (GPUs: one work-item per output column, column sums in local memory,
// then the left-right check kernel). UAV_SAD_LAYOUT=bands|columns overrides the choice.
#include <algorithm>
#include <string>

#include "cl/launch.hpp"
#include "cl/launchers.hpp"
#include "fallback/sad_disparity.hpp"

namespace uav::cl_launch {

namespace {

using fallback::SadGeometry;

constexpr int kColumnsGroup = 64;  ///< work-items (output columns) per group, columns layout

/// Local memory the columns layout needs for groups of `gx` columns.
std::size_t columns_local_bytes(const SadParams& p, int r, int gx, std::size_t esize) {
  const std::size_t nc = gx + 2 * r;
  return std::size_t(p.num_disparities) * nc * esize + nc * 4 +
         std::size_t(gx + p.num_disparities - 1) * 4;
}

/// True for the columns layout: the default on non-CPU devices whose local memory holds a
/// group's column sums; UAV_SAD_LAYOUT=bands|columns forces one.
bool use_columns(cl_detail::Launch& l, const SadParams& p, int r, std::size_t esize) {
  const cl::Device dev = l.queue().getInfo<CL_QUEUE_DEVICE>();
  const bool fits =
      columns_local_bytes(p, r, kColumnsGroup, esize) <= dev.getInfo<CL_DEVICE_LOCAL_MEM_SIZE>() &&
      std::size_t(kColumnsGroup) <= dev.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
  const std::string& forced = l.runtime().sad_layout;
  if (forced == "bands") return false;
  if (forced == "columns") return fits;
  return fits && l.device_type() != "CPU";
}

void match_bands(cl_detail::Launch& l, const std::vector<const kernels::KernelSource*>& src,
                 const std::string& opts, const SadParams& p, const SadGeometry& g, int dp,
                 std::size_t esize, cl::Buffer& fl, cl::Buffer& fr, int fr_pitch, cl::Buffer& gl,
                 cl::Buffer& out) {
  const int h = g.height;
  // Bands: a few per compute unit, so that the column-sum start-up (block_size rows per
  // band) stays small against the rows each band slides over.
  const int cu = std::max(1, int(l.device().compute_units));
  const int rows_per_band = std::max(8, (h + 4 * cu - 1) / (4 * cu));
  const int bands = (h + rows_per_band - 1) / rows_per_band;
  const std::size_t nx = g.sum_cols(), slots = g.right_slots(p.num_disparities) + dp;
  cl::Buffer colsum = l.alloc(bands * nx * dp * esize);
  cl::Buffer tcol = l.alloc(bands * nx * sizeof(cl_int));
  cl::Buffer cr = l.alloc(bands * slots * esize), kr = l.alloc(bands * slots * esize);
  cl::Buffer jl = l.alloc(bands * std::size_t(g.cols()) * esize);
  cl::Kernel km = l.kernel(src, opts, "sad_disparity_match");
  cl_detail::set_args(km, fl, fr, fr_pitch, gl, g.width, h, p.num_disparities, g.dmax, g.r, g.xlo,
                      g.xhi, rows_per_band, p.texture_threshold, p.uniqueness_ratio, p.lr_max_diff,
                      p.subpixel ? 1 : 0, colsum, tcol, cr, kr, jl, out);
  l.run(km, cl::NDRange(bands), cl::NDRange(1));
}

/// False (nothing enqueued) when the built kernel cannot run groups of kColumnsGroup.
bool match_columns(cl_detail::Launch& l, const std::vector<const kernels::KernelSource*>& src,
                   const std::string& opts, const SadParams& p, const SadGeometry& g,
                   cl::Buffer& fl, cl::Buffer& fr, int fr_pitch, cl::Buffer& gl, cl::Buffer& out) {
  cl::Kernel km = l.kernel(src, opts, "sad_disparity_match");
  const cl::Device dev = l.queue().getInfo<CL_QUEUE_DEVICE>();
  if (km.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(dev) < std::size_t(kColumnsGroup))
    return false;
  const int w = g.width, h = g.height, rows = g.yhi - g.ylo + 1;
  const std::size_t n = std::size_t(w) * h;
  constexpr int kRowsPerBand = 16;
  const int bands = (rows + kRowsPerBand - 1) / kRowsPerBand;
  const int groups = (g.cols() + kColumnsGroup - 1) / kColumnsGroup;
  const int lr_on = p.lr_max_diff >= 0 ? 1 : 0;
  cl::Buffer left16 = l.alloc(n * sizeof(cl_short)), lanes = l.alloc(n);
  cl::Buffer keys = l.alloc(lr_on ? n * sizeof(cl_uint) : 4);
  if (lr_on) l.queue().enqueueFillBuffer(keys, cl_uint(0xffffffffu), 0, n * sizeof(cl_uint));
  cl_detail::set_args(km, fl, fr, fr_pitch, gl, w, h, g.dmax, g.xlo, g.xhi, kRowsPerBand,
                      p.texture_threshold, p.uniqueness_ratio, lr_on, p.subpixel ? 1 : 0, left16,
                      lanes, keys);
  l.run(km, cl::NDRange(std::size_t(groups) * kColumnsGroup, bands), cl::NDRange(kColumnsGroup, 1));
  cl::Kernel kl = l.kernel(src, opts, "sad_disparity_lr");
  cl_detail::set_args(kl, left16, lanes, keys, w, h, g.dmax, g.xlo, g.xhi, p.lr_max_diff, out);
  l.run(kl, cl::NDRange(w, h), cl::NDRange(16, 4));
  return true;
}

}  // namespace

bool sad_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SadParams& p) {
  return cl_detail::guarded("sad_disparity", [&] {
    const SadGeometry g = fallback::sad_geometry(left.cols, left.rows, p);
    if (g.empty()) {  // no pixel can be matched: nothing to compute
      disparity.setTo(fallback::sad_invalid(p));
      return true;
    }
    cl_detail::Launch l(rt, "sad_disparity");
    const int vec = l.vector_width(), nv = (p.num_disparities + vec - 1) / vec, dp = nv * vec;
    const bool c16 = fallback::sad_cost_fits_16(p), cpu = l.device_type() == "CPU";
    const std::size_t esize = c16 ? 2 : 4;
    const auto options = [&](bool columns) {
      std::string o = "-DVEC=" + std::to_string(vec) + " -DNV=" + std::to_string(nv) +
                      " -DCOST16=" + std::to_string(c16 ? 1 : 0) +
                      " -DUNALIGNED=" + std::to_string(cpu ? 1 : 0) +
                      " -DLAYOUT=" + std::to_string(columns ? 1 : 0);
      if (columns)
        o += " -DGX=" + std::to_string(kColumnsGroup) +
             " -DNDISP=" + std::to_string(p.num_disparities) + " -DR=" + std::to_string(g.r);
      return o;
    };
    const bool columns = use_columns(l, p, g.r, esize);
    const std::string opts = options(columns);
    const std::vector<const kernels::KernelSource*> src{&kernels::common, &kernels::sad_disparity};
    const int w = left.cols, h = left.rows, fr_pitch = w + vec;

    cl::Buffer in_l = l.upload(left), in_r = l.upload(right);
    cl::Buffer fl = l.alloc(std::size_t(w) * h), gl = l.alloc(std::size_t(w) * h);
    cl::Buffer fr = l.alloc(std::size_t(fr_pitch) * h);
    cl::Kernel kp = l.kernel(src, opts, "sad_disparity_prefilter");
    cl_detail::set_args(kp, in_l, in_r, w, h, p.prefilter_cap, fl, gl, fr, fr_pitch);
    // A fixed work-group shape on CPU devices: PoCL compiles one variant, not one per size.
    l.run(kp, cl::NDRange((w + vec - 1) / vec, h), cpu ? cl::NDRange(4, 4) : cl::NullRange);

    cl::Buffer out = l.alloc(std::size_t(w) * h * sizeof(cl_short), CL_MEM_WRITE_ONLY);
    if (!columns || !match_columns(l, src, opts, p, g, fl, fr, fr_pitch, gl, out))
      match_bands(l, src, options(false), p, g, dp, esize, fl, fr, fr_pitch, gl, out);
    l.download(out, disparity);
    return true;
  });
}

}  // namespace uav::cl_launch
