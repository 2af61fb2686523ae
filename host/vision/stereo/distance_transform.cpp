#include "stereo/distance_transform.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace uav::stereo {

void distance_to_zero(const cv::Mat& mask, cv::Mat& dist) {
  CV_Assert(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows;
  dist.create(mask.size(), CV_32FC1);
  if (w == 0 || h == 0) return;
  // Down each column: the squared distance to the nearest zero of that column (or "none").
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max() / 4;
  thread_local std::vector<std::int64_t> col;
  thread_local std::vector<int> gap;
  col.assign(std::size_t(w) * h, kNone);
  gap.assign(std::size_t(w), -1);  // rows since the last zero above (-1: none yet)
  for (int y = 0; y < h; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    std::int64_t* c = col.data() + std::size_t(y) * w;
    for (int x = 0; x < w; ++x) {
      int& g = gap[std::size_t(x)];
      g = !m[x] ? 0 : (g < 0 ? -1 : g + 1);
      if (g >= 0) c[x] = std::int64_t(g) * g;
    }
  }
  gap.assign(std::size_t(w), -1);
  for (int y = h - 1; y >= 0; --y) {
    const uchar* m = mask.ptr<uchar>(y);
    std::int64_t* c = col.data() + std::size_t(y) * w;
    for (int x = 0; x < w; ++x) {
      int& g = gap[std::size_t(x)];
      g = !m[x] ? 0 : (g < 0 ? -1 : g + 1);
      if (g >= 0 && std::int64_t(g) * g < c[x]) c[x] = std::int64_t(g) * g;
    }
  }
  // Along each row: the lower envelope of the parabolas (x - q)^2 + f(q) of the columns that
  // have a zero, then each pixel's minimum read off it.
  thread_local std::vector<int> v;
  thread_local std::vector<double> z;
  v.resize(std::size_t(w));
  z.resize(std::size_t(w) + 1);
  for (int y = 0; y < h; ++y) {
    const std::int64_t* f = col.data() + std::size_t(y) * w;
    float* out = dist.ptr<float>(y);
    int k = -1;
    for (int q = 0; q < w; ++q) {
      if (f[q] >= kNone) continue;
      double s = -std::numeric_limits<double>::infinity();
      while (k >= 0) {
        const int p = v[std::size_t(k)];
        s = double((f[q] + std::int64_t(q) * q) - (f[p] + std::int64_t(p) * p)) /
            double(2 * (q - p));
        if (s > z[std::size_t(k)]) break;
        --k;
      }
      if (k < 0) s = -std::numeric_limits<double>::infinity();
      ++k;
      v[std::size_t(k)] = q;
      z[std::size_t(k)] = s;
      z[std::size_t(k) + 1] = std::numeric_limits<double>::infinity();
    }
    CV_Assert(k >= 0);  // some column has a zero
    int j = 0;
    for (int x = 0; x < w; ++x) {
      while (z[std::size_t(j) + 1] < double(x)) ++j;
      const int p = v[std::size_t(j)];
      const std::int64_t d = std::int64_t(x - p) * (x - p) + f[p];
      out[x] = std::sqrt(float(d));
    }
  }
}

}  // namespace uav::stereo
