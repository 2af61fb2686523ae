// OpenCL launcher of kernels/band_mask.cl: one upload of the depth map, the erode stage once
// per 8 bands, the dilate stage once for all bands, one download per mask.
#include <algorithm>

#include "cl/launch.hpp"
#include "cl/launchers.hpp"
#include "cl/padded_image.hpp"
#include "fallback/band_mask.hpp"

namespace uav::cl_launch {

namespace {
constexpr int kMaxBandsPerErodeLaunch = 8;  // the levels travel as one float8 argument
}  // namespace

bool band_masks(Runtime& rt, const cv::Mat& depth, const std::vector<float>& max_distances_m,
                std::vector<cv::Mat>& masks, const BandMaskParams& p) {
  return cl_detail::guarded("band_masks", [&] {
    cl_detail::Launch l(rt, "band_masks");
    const bool cpu = l.device_type() == "CPU";
    const int vec = l.vector_width(), rows = cpu ? 64 : 8;
    const int w = depth.cols, h = depth.rows, nbands = int(max_distances_m.size());
    const fallback::BandMaskShape s = fallback::band_mask_shape(p);
    const std::string opts = cl_detail::vector_access_options(l) +
                             " -DROWS=" + std::to_string(rows) + " -DR=" + std::to_string(s.r) +
                             " -DEA=" + std::to_string(s.ea) + " -DEB=" + std::to_string(s.eb) +
                             " -DDA=" + std::to_string(s.da) + " -DDB=" + std::to_string(s.db);
    const cl_detail::PaddedLayout in_layout(w, h, s.r, vec);
    const cl_detail::PaddedLayout layout(w, h, std::max(s.ea + s.da, s.eb + s.db), vec);
    cl::Buffer in = cl_detail::upload_padded(l, depth, in_layout);
    cl::Buffer ev = l.alloc(layout.plane_elems() * nbands);
    cl::Buffer out = l.alloc(layout.plane_elems() * nbands);
    const int groups_x = int(cl_detail::round_up(w, vec)) / vec, groups_y = (h + rows - 1) / rows;
    cl::Kernel ke = l.kernel({&kernels::common, &kernels::vector_access, &kernels::band_mask}, opts,
                             "band_mask_erode");
    for (int b0 = 0; b0 < nbands; b0 += kMaxBandsPerErodeLaunch) {
      const int nb = std::min(kMaxBandsPerErodeLaunch, nbands - b0);
      cl_float8 t{};
      for (int b = 0; b < nb; ++b) t.s[b] = max_distances_m[b0 + b];
      cl_detail::set_args(ke, in, in_layout.pitch, in_layout.margin, ev, layout.pitch,
                          layout.margin, w, h, b0, t, s.cmin);
      l.run(ke, cl::NDRange(groups_x, groups_y, nb));
    }
    cl::Kernel kd = l.kernel({&kernels::common, &kernels::vector_access, &kernels::band_mask}, opts,
                             "band_mask_dilate");
    cl_detail::set_args(kd, ev, out, layout.pitch, layout.margin, w, h);
    l.run(kd, cl::NDRange(groups_x, groups_y, nbands));
    for (int b = 0; b < nbands; ++b) cl_detail::download_padded(l, out, layout, b, masks[b]);
    return true;
  });
}

}  // namespace uav::cl_launch
