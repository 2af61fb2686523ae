#include "stereo/flying_pixels.hpp"

#include <cmath>
#include <cstring>

#include "fallback/simd_clones.hpp"

namespace uav::stereo {

namespace {

/// flags[i] for depths c[i] with the neighbours l[i], r[i], up[i], dn[i] (in vectors). A
/// neighbour outside the image is given as the pixel itself: z / z is 1 (or NaN for an
/// invalid z), never beyond the ratio.
UAV_SIMD_CLONES void flying_loop(const float* c, const float* l, const float* r, const float* up,
                                 const float* dn, int n, float ratio, std::uint8_t* flags) {
  for (int i = 0; i < n; ++i) {
    const float z = c[i];
    const bool fr = (r[i] > 0) & (std::abs(z / r[i] - 1.0f) > ratio);
    const bool fl = (l[i] > 0) & (std::abs(z / l[i] - 1.0f) > ratio);
    const bool fd = (dn[i] > 0) & (std::abs(z / dn[i] - 1.0f) > ratio);
    const bool fu = (up[i] > 0) & (std::abs(z / up[i] - 1.0f) > ratio);
    flags[i] = std::uint8_t(fr | fl | fd | fu);
  }
}

}  // namespace

void flying_pixels_of_row(const cv::Mat& depth, int v, float ratio, std::uint8_t* flags) {
  CV_Assert(depth.type() == CV_32FC1 && v >= 0 && v < depth.rows);
  const int w = depth.cols;
  if (!(ratio > 0) || w == 0) {
    std::memset(flags, 0, std::size_t(w));
    return;
  }
  const float* row = depth.ptr<float>(v);
  const float* up = v > 0 ? depth.ptr<float>(v - 1) : row;
  const float* dn = v + 1 < depth.rows ? depth.ptr<float>(v + 1) : row;
  if (w == 1) {
    flying_loop(row, row, row, up, dn, 1, ratio, flags);
    return;
  }
  flying_loop(row, row, row + 1, up, dn, 1, ratio, flags);  // no left neighbour
  flying_loop(row + 1, row, row + 2, up + 1, dn + 1, w - 2, ratio, flags + 1);
  flying_loop(row + w - 1, row + w - 2, row + w - 1, up + w - 1, dn + w - 1, 1, ratio,
              flags + w - 1);  // no right neighbour
}

}  // namespace uav::stereo
