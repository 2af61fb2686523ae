// band_masks / band_mask entry points: validate -> OpenCL launcher -> fallback.
#include "uav/band_mask.hpp"

#include <string>

#include "fallback/band_mask.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#include "uav/error.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

namespace {

bool overlap(const cv::Mat& a, const cv::Mat& b) {
  return a.datastart < b.dataend && b.datastart < a.dataend;
}

}  // namespace

void band_masks(Runtime& rt, const cv::Mat& depth, const std::vector<float>& max_distances_m,
                std::vector<cv::Mat>& masks, const BandMaskParams& p) {
  constexpr const char* op = "band_masks";
  ops::require_image(op, "depth", depth, {CV_32FC1});
  if (max_distances_m.empty())
    throw Error(ErrorCode::InvalidArgument, std::string(op) + ": max_distances_m is empty");
  for (std::size_t b = 0; b < max_distances_m.size(); ++b)
    ops::require_positive(op, ("max_distances_m[" + std::to_string(b) + "]").c_str(),
                          max_distances_m[b]);
  ops::require_range(op, "mean_ksize", p.mean_ksize, 1, 31);
  ops::require_odd(op, "mean_ksize", p.mean_ksize);
  ops::require_range(op, "erode_ksize", p.erode_ksize, 1, 15);
  ops::require_range(op, "dilate_ksize", p.dilate_ksize, 1, 15);
  masks.resize(max_distances_m.size());
  for (std::size_t b = 0; b < masks.size(); ++b) {
    ops::prepare_output(op, depth, masks[b], depth.rows, depth.cols, CV_8UC1);
    for (std::size_t c = 0; c < b; ++c)
      if (overlap(masks[b], masks[c]))
        throw Error(ErrorCode::InvalidArgument, std::string(op) + ": masks[" + std::to_string(c) +
                                                    "] and masks[" + std::to_string(b) +
                                                    "] share memory");
  }
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::band_masks(rt, depth, max_distances_m, masks, p);
#else
        return false;
#endif
      },
      [&] { fallback::band_masks(depth, max_distances_m, masks, p); });
}

void band_mask(Runtime& rt, const cv::Mat& depth, float max_distance_m, cv::Mat& mask,
               const BandMaskParams& p) {
  std::vector<cv::Mat> masks{mask};
  band_masks(rt, depth, {max_distance_m}, masks, p);
  mask = masks[0];
}

}  // namespace uav
