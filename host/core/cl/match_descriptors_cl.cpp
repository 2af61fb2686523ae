// OpenCL launcher of kernels/match_descriptors.cl: the local-memory tiled kernel on GPUs, the
// packed-vector kernel (pack stage, then knn) on CPU devices; UAV_MATCH_VARIANT overrides.
#include <climits>
#include <string>

#include "cl/launch.hpp"
#include "cl/launchers.hpp"
#include "fallback/match_descriptors.hpp"

namespace uav::cl_launch {

namespace {

constexpr int kWorkGroup = 128;    // tiled: queries per work-group
constexpr int kTileBytes = 16384;  // tiled: local memory for train rows
constexpr int kMaxTiledDim = 256;  // tiled: the query lives in private memory
constexpr int kSteps = 8;          // vector: train rows per pass over d

// "tiled" or "vector" from UAV_MATCH_VARIANT (read by the Runtime), else tiled on GPUs for D
// up to kMaxTiledDim.
bool use_tiled(const cl_detail::Launch& l, int dim) {
  const std::string& forced = l.runtime().match_variant;
  if (forced == "tiled") return true;
  if (forced == "vector") return false;
  return l.device_type() == "GPU" && dim <= kMaxTiledDim;
}

cv::Mat wrap(std::vector<float>& v, int cols) {
  return cv::Mat(int(v.size()) / cols, cols, CV_32FC1, v.data());
}

}  // namespace

bool match_descriptors(Runtime& rt, const cv::Mat& query, const cv::Mat& train,
                       std::vector<KnnMatch>& out, const MatchParams& p) {
  const int nq = query.rows, nt = train.rows, dim = query.cols;
  if (double(std::max(nq, nt)) * dim > INT_MAX / 2) return false;  // int indexing in the kernel
  return cl_detail::guarded("match_descriptors", [&] {
    cl_detail::Launch l(rt, "match_descriptors");
    const bool tiled = use_tiled(l, dim), epi = p.epipolar != nullptr;
    const int vec = l.vector_width();
    const int pad = int(cl_detail::round_up(nq, tiled ? kWorkGroup : vec));
    std::string opts = "-DDIM=" + std::to_string(dim) + " -DEPIPOLAR=" + (epi ? "1" : "0");
    if (tiled)
      opts += " -DTILED=1 -DWG=" + std::to_string(kWorkGroup) +
              " -DTT=" + std::to_string(std::clamp(kTileBytes / (4 * dim), 1, 32));
    else
      opts += " -DTILED=0 -DVEC=" + std::to_string(vec) + " -DSTEPS=" + std::to_string(kSteps);
    const std::vector<const kernels::KernelSource*> src{&kernels::common,
                                                        &kernels::match_descriptors};

    // Host data the (non-blocking) uploads read stays alive until the blocking download.
    std::vector<float> lines, points;
    cl::Buffer lines_buf, points_buf;
    if (epi) {
      const std::vector<cv::Vec4f> l4 = fallback::match_descriptors_lines(*p.epipolar);
      if (tiled) {
        for (const cv::Vec4f& ln : l4) lines.insert(lines.end(), ln.val, ln.val + 4);
      } else {  // [block][a, b, c][lane], the last line repeated into the padding lanes
        lines.resize(std::size_t(pad) * 3);
        for (int i = 0; i < pad; ++i)
          for (int c = 0; c < 3; ++c)
            lines[std::size_t(i / vec) * 3 * vec + c * vec + i % vec] = l4[std::min(i, nq - 1)][c];
      }
      for (const cv::Point2f& pt : p.epipolar->train_points) {
        points.push_back(pt.x);
        points.push_back(pt.y);
      }
      lines_buf = l.upload(wrap(lines, tiled ? 4 : 3 * vec));
      points_buf = l.upload(wrap(points, 2));
    }
    cl::Buffer q = l.upload(query), t = l.upload(train);
    cl::Buffer idx = l.alloc(std::size_t(2) * pad * sizeof(int), CL_MEM_WRITE_ONLY);
    cl::Buffer d2 = l.alloc(std::size_t(2) * pad * sizeof(float), CL_MEM_WRITE_ONLY);
    const float max_d = epi ? p.epipolar->max_distance_px : 0.0f;

    cl::Kernel k;
    cl::Buffer packed;
    if (tiled) {
      k = l.kernel(src, opts, "match_descriptors_knn_tiled");
      if (epi)
        cl_detail::set_args(k, q, nq, t, nt, lines_buf, points_buf, max_d, idx, d2, pad);
      else
        cl_detail::set_args(k, q, nq, t, nt, idx, d2, pad);
      l.run(k, cl::NDRange(pad), cl::NDRange(kWorkGroup));
    } else {
      packed = l.alloc(std::size_t(pad) * dim * sizeof(float));
      cl::Kernel kp = l.kernel(src, opts, "match_descriptors_pack");
      cl_detail::set_args(kp, q, nq, packed);
      l.run(kp, cl::NDRange(pad / vec, dim));
      k = l.kernel(src, opts, "match_descriptors_knn");
      if (epi)
        cl_detail::set_args(k, packed, nq, t, nt, lines_buf, points_buf, max_d, idx, d2, pad);
      else
        cl_detail::set_args(k, packed, nq, t, nt, idx, d2, pad);
      l.run(k, cl::NDRange(pad / vec));
    }
    cv::Mat idx_host(2, pad, CV_32SC1), d2_host(2, pad, CV_32FC1);
    l.download(idx, idx_host);
    l.download(d2, d2_host);
    out.resize(nq);
    for (int i = 0; i < nq; ++i)
      out[i] = fallback::knn_from_squared(i, idx_host.at<int>(0, i), idx_host.at<int>(1, i),
                                          d2_host.at<float>(0, i), d2_host.at<float>(1, i));
    return true;
  });
}

}  // namespace uav::cl_launch
