// OpenCL launcher of kernels/sgm_disparity.cl: census of both images, aggregation and select in
// the layout of the device (rows: CPU devices, the twin's structure; lines: GPUs, one
// work-item per path line), then the 3x3 median when asked for.
#include <deque>
#include <string>

#include "cl/buffer_pool.hpp"
#include "cl/launch.hpp"
#include "cl/launchers.hpp"

namespace uav::cl_launch {

namespace {

using Sources = std::vector<const kernels::KernelSource*>;
/// The op's device buffers, on loan from the pool until the op has downloaded its result
/// (fresh buffers would fault in every page of the sum volumes each frame on a CPU device).
using Leases = std::deque<cl_detail::PooledBuffer>;  // stable references as it grows

const cl::Buffer& lease(Leases& leases, cl_detail::Launch& l, std::size_t bytes) {
  leases.emplace_back(l, bytes);
  return leases.back().get();
}

/// CPU devices: the twin's layout - two work-items (the halves of the paths) with their own
/// sum volumes, each selecting (select, right view and check) the rows of its second half.
void aggregate_and_select_rows(cl_detail::Launch& l, Leases& leases, const Sources& src,
                               const std::string& opts, const SgmParams& p, int w, int h, int dp,
                               const cl::Buffer& il, const cl::Buffer& codes_l,
                               const cl::Buffer& codes_r, const cl::Buffer& raw) {
  const std::size_t n = std::size_t(w) * h, ds = std::size_t(dp) + 32;
  const std::size_t row_buf = 2 * std::size_t(w + 2) * ds;
  const std::size_t per_half = 2 * ds + 3 * row_buf + 3 * 2 * std::size_t(w + 2);
  // The distances once (one work-item per row), then the two halves. The 8-bit halves read
  // 32 lanes at a time: up to 31 bytes past the last pixel's DP.
  const cl::Buffer& costs = lease(leases, l, n * dp + 32);
  const cl::Buffer& revs = lease(leases, l, std::size_t(h) * (w + dp) * sizeof(cl_ulong));
  cl::Kernel kd = l.kernel(src, opts, "sgm_disparity_cost_rows");
  cl_detail::set_args(kd, codes_l, codes_r, w, h, revs, costs);
  l.run(kd, cl::NDRange(h), cl::NDRange(1));
  const cl::Buffer& fw = lease(leases, l, n * dp * sizeof(cl_ushort));
  const cl::Buffer& bw = lease(leases, l, n * dp * sizeof(cl_ushort));
  // 8-bit lanes where every L fits a byte (as the twin decides), else 16-bit ones.
  const bool bytes = p.p1 + p.p2 + 64 <= 255;
  const std::size_t dk8 = (std::size_t(p.num_disparities) + 31) / 32 * 32, ds8 = dk8 + 64;
  const std::size_t per_half8 =
      2 * ds8 + 3 * 2 * std::size_t(w + 2) * ds8 + 3 * 2 * std::size_t(w + 2);
  const cl::Buffer& scratch =
      lease(leases, l, bytes ? 2 * per_half8 : 2 * per_half * sizeof(cl_ushort));
  cl::Kernel ka =
      l.kernel(src, opts, bytes ? "sgm_disparity_aggregate_rows8" : "sgm_disparity_aggregate_rows");
  // Two launches: the first half of the steps, then the second, where each half selects the
  // rows it reaches after the other half has done them, while its own sums are in cache; the
  // middle row of an odd height (done by both in the first launch) by itself.
  const std::size_t per_row = std::size_t(w) * dp + 3 * std::size_t(w + dp);
  const cl::Buffer& rows = lease(leases, l, 2 * per_row * sizeof(cl_short));
  const int mid = (h + 1) / 2, sub = p.subpixel ? 1 : 0;
  for (int phase = 0; phase < 2; ++phase) {
    cl_detail::set_args(ka, costs, il, w, h, p.paths, p.p1, p.p2, p.p2_edge, p.p2_edge_floor, fw,
                        bw, scratch, phase ? mid : 0, phase ? h : mid, phase, p.uniqueness_ratio,
                        sub, p.lr_max_diff, rows, raw);
    l.run(ka, cl::NDRange(2), cl::NDRange(1));
  }
  if (h % 2 == 0) return;
  cl::Kernel ks = l.kernel(src, opts, "sgm_disparity_select_rows");
  cl_detail::set_args(ks, fw, bw, w, h, (h - 1) / 2, p.uniqueness_ratio, sub, p.lr_max_diff, rows,
                      raw);
  l.run(ks, cl::NDRange(1), cl::NDRange(1));
}

/// Other devices: one work-item per line of each path direction (one launch per direction,
/// each adding to one sum volume), then select, right view and check per pixel.
void aggregate_and_select_lines(cl_detail::Launch& l, Leases& leases, const Sources& src,
                                const std::string& opts, const SgmParams& p, int w, int h, int dp,
                                const cl::Buffer& il, const cl::Buffer& codes_l,
                                const cl::Buffer& codes_r, const cl::Buffer& raw) {
  const std::size_t n = std::size_t(w) * h;
  const cl::NDRange image(cl_detail::round_up(w, 16), cl_detail::round_up(h, 4)), tile(16, 4);
  const cl::Buffer& sums = lease(leases, l, n * dp * sizeof(cl_ushort));
  cl::Kernel ka = l.kernel(src, opts, "sgm_disparity_aggregate");
  static const int kDirs[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                  {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  for (int i = 0; i < p.paths; ++i) {
    const int dx = kDirs[i][0], dy = kDirs[i][1];
    const int lines = dx == 0 ? w : dy == 0 ? h : w + h - 1;
    cl_detail::set_args(ka, codes_l, codes_r, il, w, h, dx, dy, lines, p.p1, p.p2, p.p2_edge,
                        p.p2_edge_floor, i == 0 ? 1 : 0, sums);
    l.run(ka, cl::NDRange(cl_detail::round_up(lines, 8)), cl::NDRange(8));
  }
  const cl::Buffer& best = lease(leases, l, n * sizeof(cl_int));
  cl::Kernel ks = l.kernel(src, opts, "sgm_disparity_select");
  cl_detail::set_args(ks, sums, w, h, p.uniqueness_ratio, p.subpixel ? 1 : 0, raw, best);
  l.run(ks, image, tile);
  if (p.lr_max_diff < 0) return;
  const cl::Buffer& right_lane = lease(leases, l, n * sizeof(cl_int));
  cl::Kernel kr = l.kernel(src, opts, "sgm_disparity_right");
  cl_detail::set_args(kr, sums, w, h, right_lane);
  l.run(kr, image, tile);
  cl::Kernel kl = l.kernel(src, opts, "sgm_disparity_lr");
  cl_detail::set_args(kl, best, right_lane, w, h, p.lr_max_diff, raw);
  l.run(kl, image, tile);
}

}  // namespace

bool sgm_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p) {
  return cl_detail::guarded("sgm_disparity", [&] {
    cl_detail::Launch l(rt, "sgm_disparity");
    Leases leases;  // given back after the blocking download below
    const int vec = l.vector_width();
    const int w = left.cols, h = left.rows;
    const int dp = int(cl_detail::round_up(std::size_t(p.num_disparities), std::size_t(vec)));
    const std::string opts = "-DVEC=" + std::to_string(vec) + " -DDP=" + std::to_string(dp) +
                             " -DCW=" + std::to_string(p.census_width) +
                             " -DCH=" + std::to_string(p.census_height) +
                             " -DDISP=" + std::to_string(p.num_disparities) +
                             " -DMINDISP=" + std::to_string(p.min_disparity);
    const Sources src{&kernels::common, &kernels::sgm_disparity};
    const std::size_t n = std::size_t(w) * h;
    leases.push_back(cl_detail::pooled_upload(l, left));
    const cl::Buffer& il = leases.back().get();
    leases.push_back(cl_detail::pooled_upload(l, right));
    const cl::Buffer& ir = leases.back().get();
    const cl::Buffer& cl_codes = lease(leases, l, n * sizeof(cl_ulong));
    const cl::Buffer& cr_codes = lease(leases, l, n * sizeof(cl_ulong));
    // CPU devices: 16 pixels per work-item (explicit vectors) in the census and the median;
    // others: one pixel each.
    const bool cpu = vec == 16;
    cl::Kernel kc = l.kernel(src, opts, cpu ? "sgm_disparity_census16" : "sgm_disparity_census");
    const cl::NDRange image(cl_detail::round_up(w, 16), cl_detail::round_up(h, 4));
    const cl::NDRange census_range = cpu ? cl::NDRange((w + 15) / 16, h) : image;
    const cl::NDRange census_tile = cpu ? cl::NullRange : cl::NDRange(16, 4);
    cl_detail::set_args(kc, il, w, h, p.census_threshold, cl_codes);
    l.run(kc, census_range, census_tile);
    cl_detail::set_args(kc, ir, w, h, p.census_threshold, cr_codes);
    l.run(kc, census_range, census_tile);

    const cl::Buffer& raw = lease(leases, l, n * sizeof(cl_short));
    if (vec == 16)
      aggregate_and_select_rows(l, leases, src, opts, p, w, h, dp, il, cl_codes, cr_codes, raw);
    else
      aggregate_and_select_lines(l, leases, src, opts, p, w, h, dp, il, cl_codes, cr_codes, raw);
    if (!p.median) {
      l.download(raw, disparity);
      return true;
    }
    const cl::Buffer& out = lease(leases, l, n * sizeof(cl_short));
    cl::Kernel km = l.kernel(src, opts, cpu ? "sgm_disparity_median16" : "sgm_disparity_median");
    cl_detail::set_args(km, raw, w, h, out);
    l.run(km, cpu ? census_range : image, cpu ? census_tile : cl::NDRange(16, 4));
    l.download(out, disparity);
    return true;
  });
}

}  // namespace uav::cl_launch
