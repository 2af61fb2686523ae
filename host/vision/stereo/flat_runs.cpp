// Flat masks, flat row runs and left-right run matching for the hybrid matcher.
#include "stereo/flat_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "stereo/sift_stereo.hpp"

namespace uav::stereo {

namespace {

// Clears `flat` where the 3x3 mean of `grey` differs from a 4-neighbour's by more than t.
// The mean is box_filter's on the grey levels as floats (border replicate): its sums of
// whole numbers are exact, so it is the integer 3x3 sum times 1/9, computed here so.
void cut_at_steps(const cv::Mat& grey, int threshold, cv::Mat& flat) {
  const int w = grey.cols, h = grey.rows;
  thread_local cv::Mat row_sums, mean;
  row_sums.create(h, w, CV_16UC1);
  mean.create(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y) {
    const uchar* g = grey.ptr<uchar>(y);
    std::uint16_t* rs = row_sums.ptr<std::uint16_t>(y);
    rs[0] = std::uint16_t(g[0] + g[0] + g[std::min(1, w - 1)]);
    for (int x = 1; x < w - 1; ++x) rs[x] = std::uint16_t(g[x - 1] + g[x] + g[x + 1]);
    if (w > 1) rs[w - 1] = std::uint16_t(g[w - 2] + g[w - 1] + g[w - 1]);
  }
  const float scale = 1.0f / 9.0f;
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* a = row_sums.ptr<std::uint16_t>(std::max(y - 1, 0));
    const std::uint16_t* b = row_sums.ptr<std::uint16_t>(y);
    const std::uint16_t* c = row_sums.ptr<std::uint16_t>(std::min(y + 1, h - 1));
    float* m = mean.ptr<float>(y);
    for (int x = 0; x < w; ++x) m[x] = float(int(a[x]) + int(b[x]) + int(c[x])) * scale;
  }
  const float t = float(threshold);
  for (int y = 0; y < h; ++y) {
    const float* m = mean.ptr<float>(y);
    const float* up = mean.ptr<float>(std::max(y - 1, 0));
    const float* down = mean.ptr<float>(std::min(y + 1, h - 1));
    uchar* f = flat.ptr<uchar>(y);
    auto cut = [&](int x, int xl, int xr) {
      const float v = m[x];
      const float across = std::max(std::abs(m[xl] - v), std::abs(m[xr] - v));
      const float along = std::max(std::abs(up[x] - v), std::abs(down[x] - v));
      f[x] = std::max(across, along) > t ? uchar(0) : f[x];
    };
    cut(0, 0, std::min(1, w - 1));
    for (int x = 1; x < w - 1; ++x) cut(x, x - 1, x + 1);  // the interior: no clamps, vectors
    if (w > 1) cut(w - 1, w - 2, w - 1);
  }
}

}  // namespace

cv::Mat flat_mask(Runtime& rt, const cv::Mat& grey, const FlatMaskParams& p) {
  cv::Mat flat = low_texture_mask(rt, grey, p.ksize, p.threshold);
  if (p.edge_threshold > 0) flat &= low_texture_mask(rt, grey, 3, p.edge_threshold);
  if (p.step_threshold > 0) cut_at_steps(grey, p.step_threshold, flat);
  return flat;
}

void flat_runs(const cv::Mat& flat, const cv::Mat& grey, int y, std::vector<FlatRun>& out) {
  out.clear();
  const uchar* f = flat.ptr<uchar>(y);
  const uchar* g = grey.ptr<uchar>(y);
  const int w = flat.cols;
  for (int x = 0; x < w;) {
    if (!f[x]) {
      ++x;
      continue;
    }
    int xe = x, sum = 0;
    while (xe + 1 < w && f[xe + 1]) ++xe;
    for (int k = x; k <= xe; ++k) sum += g[k];
    out.push_back({x, xe, float(sum) / float(xe - x + 1)});
    x = xe + 1;
  }
}

bool match_flat_run(const FlatRun& a, const std::vector<FlatRun>& right_runs, int width,
                    const RunMatchParams& p, RunMatch& out) {
  const bool at_left = a.x0 == 0, at_right = a.x1 == width - 1;
  if (at_left && at_right) return false;
  auto in_range = [&](int d) { return d >= p.min_disparity && d <= p.max_disparity; };
  int found = 0;
  RunMatch m;
  for (const FlatRun& b : right_runs) {
    if (std::abs(a.mean - b.mean) > p.intensity_tol) continue;
    const int dl = a.x0 - b.x0, dr = a.x1 - b.x1;
    RunMatch c;
    if (at_left) {
      if (b.x0 != 0 || !in_range(dr)) continue;
      c.has_right = true;
    } else if (at_right) {
      if (b.x0 == 0 || !in_range(dl) || b.x1 < a.x1 - dl - 1) continue;
      c.has_left = true;
    } else {
      if (b.x0 == 0 || b.x1 == width - 1 || !in_range(dl) || !in_range(dr)) continue;
      const double slant = p.max_slant * std::max(dl, dr) / p.focal_px * (a.x1 - a.x0);
      if (std::abs(dl - dr) > 1 + slant) continue;
      c.has_left = c.has_right = true;
    }
    c.d_left = float(dl);
    c.d_right = float(dr);
    m = c;
    if (++found > 1) return false;
  }
  if (found != 1) return false;
  out = m;
  return true;
}

}  // namespace uav::stereo
