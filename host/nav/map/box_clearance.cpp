// Exact distance transform to grid squares and segment-square distances (maths in the header).
#include "map/box_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace uav::map_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// e[k] = min_i (k - 1/2 - i)^2 + h[i] over finite h, k = 0..n: the lower envelope of the
/// parabolas with vertices at the integers i (Felzenszwalb & Huttenlocher's sweep) evaluated
/// at the half-integers -1/2 .. n - 1/2. `inv2[k]` = 1 / (2k). False when h has no finite value.
bool envelope_half(const double* h, int n, const double* inv2, int* v, double* z, double* e) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(h[q] < kInf)) continue;
    const double fq = h[q] + double(q) * q;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[k];
      s = (fq - (h[p] + double(p) * p)) * inv2[q - p];
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : s;
    z[k + 1] = kInf;
  }
  if (k < 0) return false;
  int j = 0;
  for (int x = 0; x <= n; ++x) {
    const double y = x - 0.5;
    while (z[j + 1] < y) ++j;
    const double d = y - v[j];
    e[x] = d * d + h[v[j]];
  }
  return true;
}

}  // namespace

void box_distance_transform(const cv::Mat& mask, cv::Mat& dist, DistanceScratch& sc) {
  CV_Assert(mask.type() == CV_8UC1);
  const int rows = mask.rows, cols = mask.cols;
  // Column pass (swept row by row): rows to the nearest obstacle above and below in each
  // column, turned into the squared vertical term f(k)^2.
  constexpr int kNone = 1 << 29;
  sc.above.resize(static_cast<std::size_t>(rows) * cols);
  sc.below.resize(sc.above.size());
  sc.run.assign(cols, kNone);
  for (int r = 0; r < rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    int* a = &sc.above[static_cast<std::size_t>(r) * cols];
    for (int c = 0; c < cols; ++c) a[c] = sc.run[c] = m[c] ? 0 : std::min(sc.run[c] + 1, kNone);
  }
  std::fill(sc.run.begin(), sc.run.end(), kNone);
  for (int r = rows - 1; r >= 0; --r) {
    const uchar* m = mask.ptr<uchar>(r);
    int* b = &sc.below[static_cast<std::size_t>(r) * cols];
    for (int c = 0; c < cols; ++c) b[c] = sc.run[c] = m[c] ? 0 : std::min(sc.run[c] + 1, kNone);
  }
  // Row pass: D^2(x) = min(h(x), E(x - 1/2), E(x + 1/2)) with E the envelope of h.
  dist.create(rows, cols, CV_32FC1);
  sc.h.resize(cols);
  sc.e.resize(cols + 1);
  sc.z.resize(cols + 2);
  sc.v.resize(cols + 1);
  sc.inv2.assign(cols + 1, 0.0);
  for (int k = 1; k <= cols; ++k) sc.inv2[k] = 0.5 / k;
  double* h = sc.h.data();
  const double* e = sc.e.data();
  for (int r = 0; r < rows; ++r) {
    const int* a = &sc.above[static_cast<std::size_t>(r) * cols];
    const int* b = &sc.below[static_cast<std::size_t>(r) * cols];
    for (int c = 0; c < cols; ++c) {
      const int k = std::min(a[c], b[c]);
      const double f = k >= kNone ? kInf : std::max(0.0, k - 0.5);
      h[c] = f * f;
    }
    float* d = dist.ptr<float>(r);
    if (!envelope_half(h, cols, sc.inv2.data(), sc.v.data(), sc.z.data(), sc.e.data())) {
      std::fill(d, d + cols, kFarCells);
      continue;
    }
    for (int c = 0; c < cols; ++c)
      d[c] = std::sqrt(static_cast<float>(std::min(h[c], std::min(e[c], e[c + 1]))));
  }
}

double segment_square_dist2(cv::Point2d p, cv::Point2d q, int c, int r) {
  // Liang-Barsky: does the segment meet the square?
  const double dx = q.x - p.x, dy = q.y - p.y;
  double t0 = 0, t1 = 1;
  auto clip = [&](double den, double num) {  // keep t with den * t <= num
    if (den == 0) return num >= 0;
    const double t = num / den;
    if (den > 0)
      t1 = std::min(t1, t);
    else
      t0 = std::max(t0, t);
    return t0 <= t1;
  };
  if (clip(-dx, p.x - c) && clip(dx, c + 1 - p.x) && clip(-dy, p.y - r) && clip(dy, r + 1 - p.y))
    return 0;
  double best = std::min(point_square_dist2(p.x, p.y, c, r), point_square_dist2(q.x, q.y, c, r));
  const double len2 = dx * dx + dy * dy;
  for (int k = 0; k < 4; ++k) {
    const double cx = c + (k & 1), cy = r + (k >> 1);
    double t = len2 > 0 ? ((cx - p.x) * dx + (cy - p.y) * dy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double ex = p.x + t * dx - cx, ey = p.y + t * dy - cy;
    best = std::min(best, ex * ex + ey * ey);
  }
  return best;
}

}  // namespace uav::map_detail
