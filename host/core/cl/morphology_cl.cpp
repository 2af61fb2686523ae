// OpenCL launcher of kernels/morphology.cl: rows then columns per erode / dilate (two
// launches; four for open and close), all on padded device images.
#include <algorithm>

#include "cl/launch.hpp"
#include "cl/launchers.hpp"
#include "cl/padded_image.hpp"

namespace uav::cl_launch {

bool morphology(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const MorphParams& p) {
  return cl_detail::guarded("morphology", [&] {
    cl_detail::Launch l(rt, "morphology");
    const int vec = l.vector_width(), w = src.cols, h = src.rows;
    const int a = p.ksize / 2, b = p.ksize - 1 - a;
    const cl_detail::PaddedLayout layout(w, h, std::max(a, b), vec);
    const cl::NDRange global(cl_detail::round_up(w, vec) / vec, h);
    const std::string opts = cl_detail::vector_access_options(l);
    // One erode or dilate: in -> rows -> tmp -> cols -> out.
    auto stage = [&](bool is_max, const cl::Buffer& in, const cl::Buffer& tmp,
                     const cl::Buffer& out) {
      cl::Kernel kr = l.kernel({&kernels::common, &kernels::vector_access, &kernels::morphology},
                               opts, is_max ? "morphology_dilate_rows" : "morphology_erode_rows");
      cl_detail::set_args(kr, in, tmp, layout.pitch, layout.margin, w, h, a, b);
      l.run(kr, global);
      cl::Kernel kc = l.kernel({&kernels::common, &kernels::vector_access, &kernels::morphology},
                               opts, is_max ? "morphology_dilate_cols" : "morphology_erode_cols");
      cl_detail::set_args(kc, tmp, out, layout.pitch, layout.margin, h, a, b);
      l.run(kc, global);
    };
    cl::Buffer in = cl_detail::upload_padded(l, src, layout);
    cl::Buffer tmp = l.alloc(layout.plane_elems()), out = l.alloc(layout.plane_elems());
    const bool first_max = p.op == MorphOp::Dilate || p.op == MorphOp::Close;
    stage(first_max, in, tmp, out);
    if (p.op == MorphOp::Open || p.op == MorphOp::Close) stage(!first_max, out, tmp, out);
    cl_detail::download_padded(l, out, layout, 0, dst);
    return true;
  });
}

}  // namespace uav::cl_launch
