// Device images whose rows carry margins and padding, for kernels that read past the image's
// left / right edge with whole-vector loads and mask the lanes outside (band_mask, morphology).
#pragma once
#include <opencv2/core.hpp>
#include <string>

#include "cl/launch.hpp"

namespace uav::cl_detail {

/// Row layout of a padded device image, in elements: row y of plane k starts at
/// (k * rows + y) * pitch + margin; `margin` elements before and at least `margin` after the
/// image's cols, cols rounded up to a multiple of `vec`. Margins and padding are uninitialised.
struct PaddedLayout {
  int cols = 0, rows = 0, margin = 0, pitch = 0;
  PaddedLayout(int cols_, int rows_, int margin_, int vec);
  std::size_t plane_elems() const { return std::size_t(pitch) * rows; }
};

/// Build options of kernels/vector_access.cl for this device: "-DVEC=<n> -DUNALIGNED_VECTORS=
/// 0|1" (byte-aligned vector dereferences on CPU devices, vloadN / vstoreN elsewhere).
std::string vector_access_options(const Launch& l);

/// Uploads `m` (any stride) into a new buffer laid out as `layout` (one plane).
cl::Buffer upload_padded(Launch& l, const cv::Mat& m, const PaddedLayout& layout);
/// Copies plane `plane` of `buf` (laid out as `layout`, elements of dst's size) into `dst`
/// (already allocated; any stride). Blocking.
void download_padded(Launch& l, const cl::Buffer& buf, const PaddedLayout& layout,
                     std::size_t plane, cv::Mat& dst);

}  // namespace uav::cl_detail
