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
  // Along each row: the lower envelope of the parabolas (x - p)^2 + f(p) of the columns that
  // have a zero, then each pixel's minimum read off it. The envelope's breakpoints are kept
  // as fractions num / den (den > 0; den 0 = beyond the row) and compared by cross products,
  // exactly and without a division in the loop.
  thread_local std::vector<int> v;
  thread_local std::vector<std::int64_t> num, den;
  v.resize(std::size_t(w));
  num.resize(std::size_t(w) + 1);
  den.resize(std::size_t(w) + 1);
  for (int y = 0; y < h; ++y) {
    const std::int64_t* f = col.data() + std::size_t(y) * w;
    float* out = dist.ptr<float>(y);
    int k = -1;
    for (int q = 0; q < w; ++q) {
      if (f[q] >= kNone) continue;
      const std::int64_t fq = f[q] + std::int64_t(q) * q;
      std::int64_t sn = 0, sd = 0;  // breakpoint with the envelope's last parabola
      while (k >= 0) {
        const int p = v[std::size_t(k)];
        sn = fq - (f[p] + std::int64_t(p) * p);
        sd = 2 * std::int64_t(q - p);
        // Keep p while the breakpoint lies right of p's own left breakpoint (k = 0: none).
        if (k == 0 || sn * den[std::size_t(k)] > num[std::size_t(k)] * sd) break;
        --k;
      }
      ++k;
      v[std::size_t(k)] = q;
      num[std::size_t(k)] = sn;
      den[std::size_t(k)] = sd;  // k = 0: unused (minus infinity)
    }
    CV_Assert(k >= 0);  // some column has a zero
    const int last = k;
    int j = 0;
    for (int x = 0; x < w; ++x) {
      // Next parabola once its left breakpoint is below x.
      while (j < last && num[std::size_t(j) + 1] < std::int64_t(x) * den[std::size_t(j) + 1]) ++j;
      const int p = v[std::size_t(j)];
      const std::int64_t d = std::int64_t(x - p) * (x - p) + f[p];
      out[x] = std::sqrt(float(d));
    }
  }
}

}  // namespace uav::stereo
