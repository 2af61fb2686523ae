// remap_bilinear (CPU): fixed-point coordinates of a row (vectorised), then the four taps.
#include "remap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "row_clones.hpp"
#include "util/parallel.hpp"

namespace uav::fallback {

namespace {

/// Coordinate x32 rounded half to even (adding and removing 1.5 * 2^23 rounds exactly for
/// |v| < 2^22); not finite or |v| >= 2^21 -> -2^21, outside every image. Written with bit
/// masks (no branch, no out-of-range conversion) so that the loop vectorises.
void remap_fixed(const float* m, int n, int* out) {
  for (int i = 0; i < n; ++i) {
    const float v = m[i] * 32.0f;
    const std::uint32_t ok = 0u - std::uint32_t(std::fabs(v) < 2097152.0f);
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    bits &= ok;  // 0.0f where not ok
    float safe;
    std::memcpy(&safe, &bits, sizeof safe);
    const int x = int((safe + 12582912.0f) - 12582912.0f);
    out[i] = int((std::uint32_t(x) & ok) | (std::uint32_t(-2097152) & ~ok));
  }
}

inline int tap(const cv::Mat& src, int xx, int yy) {
  return (xx >= 0 && xx < src.cols && yy >= 0 && yy < src.rows) ? src.ptr<std::uint8_t>(yy)[xx] : 0;
}

/// Rows [y0, y1) in three loops per row: coordinates (vectorised); the four taps of each
/// pixel packed into 32 bits (the gathers, scalar); then, vectorised,
/// s = 32 h0 + b (h1 - h0), h_j = 32 p_0j + a (p_1j - p_0j) (= sum_ij w_ij p_ij exactly).
UAV_ROW_CLONES void remap_rows(const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y,
                               cv::Mat& dst, int y0, int y1) {
  const int w = dst.cols;
  std::vector<int> xs(w), ys(w), off(w);
  std::vector<std::uint32_t> taps(w);
  const unsigned inner_w = unsigned(src.cols - 1), inner_h = unsigned(src.rows - 1);
  const std::size_t step = src.step[0];
  for (int y = y0; y < y1; ++y) {
    remap_fixed(map_x.ptr<float>(y), w, xs.data());
    remap_fixed(map_y.ptr<float>(y), w, ys.data());
    for (int x = 0; x < w; ++x) {
      const int x0 = xs[x] >> 5, yy = ys[x] >> 5;
      const bool in = (unsigned(x0) < inner_w) & (unsigned(yy) < inner_h);
      off[x] = in ? yy * int(step) + x0 : -1;
    }
    for (int x = 0; x < w; ++x) {
      if (off[x] >= 0) {
        const std::uint8_t* s = src.data + off[x];
        std::uint16_t top, bottom;
        std::memcpy(&top, s, 2);
        std::memcpy(&bottom, s + step, 2);
        taps[x] = std::uint32_t(top) | std::uint32_t(bottom) << 16;  // little endian
      } else {
        const int x0 = xs[x] >> 5, yy = ys[x] >> 5;
        taps[x] = std::uint32_t(tap(src, x0, yy)) | std::uint32_t(tap(src, x0 + 1, yy)) << 8 |
                  std::uint32_t(tap(src, x0, yy + 1)) << 16 |
                  std::uint32_t(tap(src, x0 + 1, yy + 1)) << 24;
      }
    }
    std::uint8_t* out = dst.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int a = xs[x] & 31, b = ys[x] & 31;
      const std::uint32_t t = taps[x];
      const int p00 = int(t & 255), p10 = int(t >> 8 & 255), p01 = int(t >> 16 & 255),
                p11 = int(t >> 24);
      const int h0 = 32 * p00 + a * (p10 - p00), h1 = 32 * p01 + a * (p11 - p01);
      out[x] = std::uint8_t((32 * h0 + b * (h1 - h0) + 512) >> 10);
    }
  }
}

}  // namespace

void remap_bilinear(const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y, cv::Mat& dst) {
  util::parallel_bands(dst.rows, std::min(4 * util::parallel_threads(), dst.rows / 16),
                       [&](int y0, int y1) { remap_rows(src, map_x, map_y, dst, y0, y1); });
}

}  // namespace uav::fallback
