// OpenCL launchers of kernels/pyramid.cl: the whole SIFT scale space and MOPS pyramid stay on
// the device in pooled buffers; outputs are read back without blocking (SIFT: one read per
// octave), then one finish().
#include "cl/buffer_pool.hpp"
#include "cl/gaussian_device.hpp"
#include "cl/launchers.hpp"
#include "fallback/pyramid.hpp"

namespace uav::cl_launch {

namespace {

std::vector<const kernels::KernelSource*> sources() {
  return {&kernels::common, &kernels::gaussian, &kernels::pyramid};
}

std::string options(const cl_detail::Launch& l, const cv::Mat& src) {
  return cl_detail::gaussian_options(l) +
         (src.depth() == CV_8U ? " -DSRC_T=uchar" : " -DSRC_T=float");
}

std::size_t bytes_of(cv::Size s) {
  return std::size_t(s.area()) * sizeof(float);
}

cl::NDRange grid(cv::Size s, int vec) {
  return cl::NDRange((s.width + vec - 1) / vec, s.height);
}

// (Re)allocates `dst` as a continuous s-sized f32 image and reads the dense device image
// `buf` into it without blocking (`dst` and `buf` must live until the queue finishes).
void read_async(cl_detail::Launch& l, const cl::Buffer& buf, cv::Size s, cv::Mat& dst) {
  dst.create(s, CV_32FC1);
  if (!dst.isContinuous()) dst = cv::Mat(s, CV_32FC1);
  l.queue().enqueueReadBuffer(buf, CL_FALSE, 0, bytes_of(s), dst.data);
}

// The input as a dense f32 device image of src's size (u8 scaled by `scale`) in `out`, or
// the upload itself for f32.
const cl::Buffer& to_float(cl_detail::Launch& l, const cv::Mat& src, const cl::Buffer& in,
                           const std::string& opts, float scale, cl_detail::PooledBuffer& out) {
  if (src.depth() == CV_32F) return in;
  out = cl_detail::PooledBuffer(l, bytes_of(src.size()));
  cl::Kernel k = l.kernel(sources(), opts, "sift_scale_space_convert");
  cl_detail::set_args(k, in, src.cols, out.get(), src.cols, src.rows, scale);
  cl_detail::run_image_kernel(l, k, grid(src.size(), l.vector_width()));
  return out.get();
}

// The images of one octave, G[0..L-1] then D[0..L-2], as planes `stride` bytes apart in one
// device buffer (sub-buffers per plane) and one host block that g and d view, so that the
// octave comes back in a single read.
struct OctaveBlock {
  cl_detail::PooledBuffer device;
  std::vector<cl::Buffer> planes;
};

// Points g and d at the planes of one host block and returns its start. The block g and d
// already view is reused when its layout matches (a caller that keeps its ScaleSpace across
// calls then writes into the same memory every time).
uchar* host_block(std::vector<cv::Mat>& g, std::vector<cv::Mat>& d, int levels, cv::Size s,
                  std::size_t stride) {
  const int count = 2 * levels - 1;
  const std::size_t total = stride * count;
  g.resize(levels);
  d.resize(levels - 1);
  auto plane = [&](int k) -> cv::Mat& { return k < levels ? g[k] : d[k - levels]; };
  const uchar* start = g[0].datastart;
  bool same = start && std::size_t(g[0].dataend - start) == total;
  for (int k = 0; same && k < count; ++k) {
    const cv::Mat& m = plane(k);
    same = m.type() == CV_32FC1 && m.size() == s && m.datastart == start &&
           m.data == start + k * stride;
  }
  if (!same) {
    cv::Mat block(1, int(total / sizeof(float)), CV_32FC1);
    const int n = s.area(), step = int(stride / sizeof(float));
    for (int k = 0; k < count; ++k)
      plane(k) = block.colRange(k * step, k * step + n).reshape(1, s.height);
  }
  return g[0].data;
}

OctaveBlock device_block(cl_detail::Launch& l, int count, std::size_t stride) {
  OctaveBlock b{cl_detail::PooledBuffer(l, stride * count), {}};
  cl::Buffer parent = b.device.get();
  for (int k = 0; k < count; ++k) {
    const cl_buffer_region region{stride * k, stride};
    b.planes.push_back(
        parent.createSubBuffer(CL_MEM_READ_WRITE, CL_BUFFER_CREATE_TYPE_REGION, &region));
  }
  return b;
}

}  // namespace

bool sift_scale_space(Runtime& rt, const cv::Mat& src, ScaleSpace& out,
                      const SiftScaleSpaceParams& p) {
  return cl_detail::guarded("sift_scale_space", [&] {
    const fallback::SiftPlan plan = fallback::sift_plan(src.size(), p);
    cl_detail::Launch l(rt, "sift_scale_space");
    const std::string opts = options(l, src);
    const int vec = l.vector_width(), levels = p.intervals + 3, n = int(plan.sizes.size());
    const float scale = src.depth() == CV_8U ? 1.0f / 255.0f : 1.0f;
    cl_detail::PooledBuffer in = cl_detail::pooled_upload(l, src), base_lease;
    const cl::Buffer* base = &in.get();
    if (p.upsample) {
      base_lease = cl_detail::PooledBuffer(l, bytes_of(plan.sizes[0]));
      base = &base_lease.get();
      cl::Kernel k = l.kernel(sources(), opts, "sift_scale_space_upsample");
      cl_detail::set_args(k, in.get(), src.cols, *base, src.cols, src.rows, scale);
      cl_detail::run_image_kernel(l, k,
                                  cl::NDRange((src.cols + vec / 2 - 1) / (vec / 2), src.rows));
    } else {
      base = &to_float(l, src, in.get(), opts, scale, base_lease);
    }
    std::vector<cl::Buffer> wts;
    for (const auto& h : plan.halves) wts.push_back(cl_detail::gaussian_weights(l, h));
    auto radius = [&](int i) { return int(plan.halves[i].size()) - 1; };
    cl_detail::PooledBuffer tmp(l, bytes_of(plan.sizes[0]));
    cl::Kernel rows = l.kernel(sources(), opts, "gaussian_blur_rows");
    cl::Kernel cols_dog = l.kernel(sources(), opts, "sift_scale_space_cols_dog");
    cl::Kernel decimate = l.kernel(sources(), opts, "sift_scale_space_decimate");
    out.gaussians.resize(n);
    out.dogs.resize(n);
    // Sub-buffer offsets must be multiples of the device's base address alignment.
    const cl::Device dev = l.queue().getInfo<CL_QUEUE_DEVICE>();
    const std::size_t align = dev.getInfo<CL_DEVICE_MEM_BASE_ADDR_ALIGN>() / 8;
    std::vector<OctaveBlock> blocks;  // every octave, alive until finish()
    for (int o = 0; o < n; ++o) {
      const cv::Size s = plan.sizes[o];
      const std::size_t stride = cl_detail::round_up(bytes_of(s), align);
      blocks.push_back(device_block(l, 2 * levels - 1, stride));
      const std::vector<cl::Buffer>& g = blocks.back().planes;
      auto dog = [&](int i) -> const cl::Buffer& { return g[levels + i]; };
      if (o == 0) {
        cl_detail::gaussian_blur_device(l, *base, tmp.get(), g[0], s.width, s.height, 1, wts[0],
                                        radius(0), Border::Replicate);
      } else {
        const cv::Size ps = plan.sizes[o - 1];
        cl_detail::set_args(decimate, blocks[o - 1].planes[p.intervals], g[0], ps.width, s.width,
                            s.height);
        cl_detail::run_image_kernel(l, decimate, grid(s, vec));
      }
      for (int i = 1; i < levels; ++i) {
        cl_detail::set_args(rows, g[i - 1], s.width, tmp.get(), s.width, s.height, radius(i),
                            wts[i], 0);
        cl_detail::run_image_kernel(l, rows, grid(s, vec));
        cl_detail::set_args(cols_dog, tmp.get(), g[i - 1], g[i], dog(i - 1), s.width, s.height,
                            radius(i), wts[i]);
        cl_detail::run_image_kernel(l, cols_dog, grid(s, vec));
      }
      uchar* host = host_block(out.gaussians[o], out.dogs[o], levels, s, stride);
      l.queue().enqueueReadBuffer(blocks.back().device.get(), CL_FALSE, 0,
                                  stride * (2 * levels - 1), host);
    }
    l.finish();
    out.sigma = p.sigma;
    out.intervals = p.intervals;
    out.upsampled = p.upsample;
    return true;
  });
}

bool mops_pyramid(Runtime& rt, const cv::Mat& src, std::vector<cv::Mat>& levels,
                  const MopsPyramidParams& p) {
  return cl_detail::guarded("mops_pyramid", [&] {
    const std::vector<cv::Size> sizes = fallback::mops_plan(src.size(), p);
    const std::vector<float> full = gaussian_kernel(p.sigma_p);
    const std::vector<float> half(full.begin() + full.size() / 2, full.end());
    const int r = int(half.size()) - 1;
    cl_detail::Launch l(rt, "mops_pyramid");
    const std::string opts = options(l, src);
    const int vec = l.vector_width();
    cl::Buffer wt = cl_detail::gaussian_weights(l, half);
    cl_detail::PooledBuffer in = cl_detail::pooled_upload(l, src), level0;
    const cl::Buffer& first = to_float(l, src, in.get(), opts, 1.0f / 255.0f, level0);
    std::vector<cl_detail::PooledBuffer> lv;  // levels 1.. (level 0 is `first`); no reallocation
    lv.reserve(sizes.size());
    cl_detail::PooledBuffer tmp(l, std::size_t((src.cols + 1) / 2) * src.rows * sizeof(float));
    cl::Kernel kr = l.kernel(sources(), opts, "mops_pyramid_rows_down");
    cl::Kernel kc = l.kernel(sources(), opts, "mops_pyramid_cols_down");
    levels.resize(sizes.size());
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      if (i > 0) {
        const cv::Size s = sizes[i - 1], d = sizes[i];
        const cl::Buffer& above = i == 1 ? first : lv[i - 2].get();
        lv.emplace_back(l, bytes_of(d));
        cl_detail::set_args(kr, above, tmp.get(), s.width, s.height, r, wt);
        cl_detail::run_image_kernel(l, kr, grid({d.width, s.height}, vec));
        cl_detail::set_args(kc, tmp.get(), lv[i - 1].get(), d.width, s.height, r, wt);
        cl_detail::run_image_kernel(l, kc, grid(d, vec));
      }
      read_async(l, i == 0 ? first : lv[i - 1].get(), sizes[i], levels[i]);
    }
    l.finish();
    return true;
  });
}

}  // namespace uav::cl_launch
