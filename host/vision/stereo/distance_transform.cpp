#include "stereo/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fallback/simd_clones.hpp"
#include "util/parallel.hpp"

namespace uav::stereo {

namespace {

constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max() / 4;  // no zero

/// One row of a column pass over n columns: each gap (rows since the column's last zero, -1
/// for none yet) steps on, and the squared gap is stored (`lower`: only where it is below the
/// stored one). Without a branch (in vectors).
UAV_SIMD_CLONES void column_step(const uchar* m, int* gap, std::int64_t* c, int n, bool lower) {
  for (int x = 0; x < n; ++x) {
    const int g = (gap[x] + (gap[x] >= 0)) & -int(m[x] != 0);
    gap[x] = g;
    const std::int64_t sq = g >= 0 ? std::int64_t(g) * g : kNone;
    c[x] = lower ? std::min(c[x], sq) : sq;
  }
}

}  // namespace

void distance_to_zero(const cv::Mat& mask, cv::Mat& dist) {
  CV_Assert(mask.type() == CV_8UC1);
  const int w = mask.cols, h = mask.rows;
  dist.create(mask.size(), CV_32FC1);
  if (w == 0 || h == 0) return;
  // Down each column: the squared distance to the nearest zero of that column (or "none").
  // Columns are independent, rows too in the second step: each step over two halves at once.
  // (Scratch of this thread, named by a reference: the halves run on other threads too.)
  thread_local std::vector<std::int64_t> col_kept;
  std::vector<std::int64_t>& col = col_kept;
  col.resize(std::size_t(w) * h);
  util::parallel_bands(w, 2, [&](int x0, int x1) {
    // Rows since the last zero (-1: none yet), per column of the band. Every entry is written
    // by the first pass (no fill before it).
    std::vector<int> gap(std::size_t(x1 - x0), -1);
    for (int y = 0; y < h; ++y)
      column_step(mask.ptr<uchar>(y) + x0, gap.data(), col.data() + std::size_t(y) * w + x0,
                  x1 - x0, false);
    std::fill(gap.begin(), gap.end(), -1);
    for (int y = h - 1; y >= 0; --y)
      column_step(mask.ptr<uchar>(y) + x0, gap.data(), col.data() + std::size_t(y) * w + x0,
                  x1 - x0, true);
  });
  // Along each row: the lower envelope of the parabolas (x - p)^2 + f(p) of the columns that
  // have a zero, then each pixel's minimum read off it. The envelope's breakpoints are kept
  // as fractions num / den (den > 0; den 0 = beyond the row) and compared by cross products,
  // exactly and without a division in the loop.
  util::parallel_bands(h, 2, [&](int y0, int y1) {
    std::vector<int> v(static_cast<std::size_t>(w));
    std::vector<std::int64_t> num(std::size_t(w) + 1), den(std::size_t(w) + 1);
    for (int y = y0; y < y1; ++y) {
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
        out[x] = float(std::int64_t(x - p) * (x - p) + f[p]);
      }
    }
    // The distances: the squares' roots, in vectors (correctly rounded, as std::sqrt).
    cv::Mat rows = dist.rowRange(y0, y1);
    cv::sqrt(rows, rows);
  });
}

}  // namespace uav::stereo
