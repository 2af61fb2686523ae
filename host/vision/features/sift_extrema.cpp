// find_sift_extrema: candidate scan (threshold, 26 neighbours) then Lowe's refinement.
#include "features/sift_extrema.hpp"
#include "fallback/simd_clones.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace uav::features {

namespace {

constexpr int kMaxSteps = 5;

// Marks in `mask` the pixels x in [x0, x1) of row `c` (rows `a` above, `b` below) with
// |v| > thr that are >= (v > 0) or <= (v < 0) their 8 neighbours in the level. Branch-free,
// so it vectorises; it rejects nearly every pixel before the 18 neighbours across levels.
UAV_SIMD_CLONES void plane_candidates(const float* a, const float* c, const float* b, int x0,
                                      int x1, float thr, unsigned char* mask) {
  for (int x = x0; x < x1; ++x) {
    const float v = c[x];
    const float mx = std::max(std::max(std::max(c[x - 1], c[x + 1]), std::max(a[x - 1], a[x])),
                              std::max(std::max(a[x + 1], b[x - 1]), std::max(b[x], b[x + 1])));
    const float mn = std::min(std::min(std::min(c[x - 1], c[x + 1]), std::min(a[x - 1], a[x])),
                              std::min(std::min(a[x + 1], b[x - 1]), std::min(b[x], b[x + 1])));
    mask[x] = static_cast<unsigned char>(((v > thr) & (v >= mx)) | ((v < -thr) & (v <= mn)));
  }
}

// The 9 + 9 neighbours in the levels below (`lo`, rows y-1..y+1) and above (`hi`).
bool across_levels(const float* const lo[3], const float* const hi[3], int x, float v) {
  if (v > 0) {
    for (int j = 0; j < 3; ++j)
      for (int i = -1; i <= 1; ++i)
        if (v < lo[j][x + i] || v < hi[j][x + i]) return false;
  } else {
    for (int j = 0; j < 3; ++j)
      for (int i = -1; i <= 1; ++i)
        if (v > lo[j][x + i] || v > hi[j][x + i]) return false;
  }
  return true;
}

// Gradient and Hessian of D at (x, y, layer) by central differences, value-scaled.
struct Taylor {
  double g[3];
  double h[3][3];
  double v;
};

Taylor taylor_at(const std::vector<cv::Mat>& dogs, int layer, int x, int y, double scale) {
  const cv::Mat &d0 = dogs[layer - 1], &d1 = dogs[layer], &d2 = dogs[layer + 1];
  auto at = [](const cv::Mat& m, int yy, int xx) { return double(m.ptr<float>(yy)[xx]); };
  Taylor t;
  const double v = at(d1, y, x);
  t.v = v * scale;
  t.g[0] = 0.5 * (at(d1, y, x + 1) - at(d1, y, x - 1)) * scale;
  t.g[1] = 0.5 * (at(d1, y + 1, x) - at(d1, y - 1, x)) * scale;
  t.g[2] = 0.5 * (at(d2, y, x) - at(d0, y, x)) * scale;
  t.h[0][0] = (at(d1, y, x + 1) + at(d1, y, x - 1) - 2 * v) * scale;
  t.h[1][1] = (at(d1, y + 1, x) + at(d1, y - 1, x) - 2 * v) * scale;
  t.h[2][2] = (at(d2, y, x) + at(d0, y, x) - 2 * v) * scale;
  t.h[0][1] = t.h[1][0] =
      0.25 *
      (at(d1, y + 1, x + 1) - at(d1, y + 1, x - 1) - at(d1, y - 1, x + 1) + at(d1, y - 1, x - 1)) *
      scale;
  t.h[0][2] = t.h[2][0] =
      0.25 * (at(d2, y, x + 1) - at(d2, y, x - 1) - at(d0, y, x + 1) + at(d0, y, x - 1)) * scale;
  t.h[1][2] = t.h[2][1] =
      0.25 * (at(d2, y + 1, x) - at(d2, y - 1, x) - at(d0, y + 1, x) + at(d0, y - 1, x)) * scale;
  return t;
}

// Solves h * off = -g (symmetric 3 x 3) by the adjugate; false when h is singular.
bool solve_offset(const Taylor& t, double off[3]) {
  const auto& h = t.h;
  const double c00 = h[1][1] * h[2][2] - h[1][2] * h[2][1];
  const double c01 = h[1][2] * h[2][0] - h[1][0] * h[2][2];
  const double c02 = h[1][0] * h[2][1] - h[1][1] * h[2][0];
  const double det = h[0][0] * c00 + h[0][1] * c01 + h[0][2] * c02;
  const double norm = std::fabs(h[0][0]) + std::fabs(h[1][1]) + std::fabs(h[2][2]) +
                      std::fabs(h[0][1]) + std::fabs(h[0][2]) + std::fabs(h[1][2]);
  if (!(std::fabs(det) > 1e-12 * norm * norm * norm) || !std::isfinite(det)) return false;
  const double c11 = h[0][0] * h[2][2] - h[0][2] * h[2][0];
  const double c12 = h[0][1] * h[2][0] - h[0][0] * h[2][1];
  const double c22 = h[0][0] * h[1][1] - h[0][1] * h[1][0];
  const double inv[3][3] = {{c00, c01, c02}, {c01, c11, c12}, {c02, c12, c22}};
  for (int i = 0; i < 3; ++i)
    off[i] = -(inv[i][0] * t.g[0] + inv[i][1] * t.g[1] + inv[i][2] * t.g[2]) / det;
  return true;
}

// Lowe's refinement of the sample (x, y, layer); appends the keypoint when it survives.
void refine(const std::vector<cv::Mat>& dogs, int octave, int layer, int x, int y,
            const SiftExtremaConfig& c, std::vector<SiftCandidate>& out) {
  const int w = dogs[0].cols, h = dogs[0].rows, s = c.intervals;
  double off[3] = {0, 0, 0};
  Taylor t{};
  bool converged = false;
  for (int step = 0; step < kMaxSteps; ++step) {
    t = taylor_at(dogs, layer, x, y, c.value_scale);
    if (!solve_offset(t, off)) return;
    if (std::fabs(off[0]) < 0.5 && std::fabs(off[1]) < 0.5 && std::fabs(off[2]) < 0.5) {
      converged = true;
      break;
    }
    if (std::fabs(off[0]) > w || std::fabs(off[1]) > h || std::fabs(off[2]) > s) return;
    x += int(std::lround(off[0]));
    y += int(std::lround(off[1]));
    layer += int(std::lround(off[2]));
    if (layer < 1 || layer > s || x < c.border || x >= w - c.border || y < c.border ||
        y >= h - c.border)
      return;
  }
  if (!converged) return;
  const double contrast = t.v + 0.5 * (t.g[0] * off[0] + t.g[1] * off[1] + t.g[2] * off[2]);
  if (std::fabs(contrast) * s < c.contrast_threshold) return;
  const double tr = t.h[0][0] + t.h[1][1];
  const double det = t.h[0][0] * t.h[1][1] - t.h[0][1] * t.h[0][1];
  const double r = c.edge_threshold;
  if (det <= 0 || tr * tr * r >= (r + 1) * (r + 1) * det) return;
  SiftCandidate k;
  k.octave = octave;
  k.layer = layer;
  k.x = float(x + off[0]);
  k.y = float(y + off[1]);
  k.sigma = float(c.sigma * std::pow(2.0, (layer + off[2]) / s));
  k.response = float(std::fabs(contrast));
  out.push_back(k);
}

}  // namespace

void find_sift_extrema(const std::vector<cv::Mat>& dogs, int octave, int layer, int row_begin,
                       int row_end, const SiftExtremaConfig& c, std::vector<SiftCandidate>& out) {
  const int w = dogs[layer].cols, h = dogs[layer].rows, b = c.border;
  const float prelim = float(0.5 * c.contrast_threshold / c.intervals / c.value_scale);
  const int y0 = std::max(row_begin, b), y1 = std::min(row_end, h - b);
  if (w - 2 * b <= 0) return;
  std::vector<unsigned char> mask(w, 0);
  for (int y = y0; y < y1; ++y) {
    const float* lo[3];
    const float* hi[3];
    for (int j = 0; j < 3; ++j) {
      lo[j] = dogs[layer - 1].ptr<float>(y - 1 + j);
      hi[j] = dogs[layer + 1].ptr<float>(y - 1 + j);
    }
    const float* centre = dogs[layer].ptr<float>(y);
    plane_candidates(dogs[layer].ptr<float>(y - 1), centre, dogs[layer].ptr<float>(y + 1), b, w - b,
                     prelim, mask.data());
    for (int x = b; x < w - b;) {
      std::uint64_t eight = 0;  // candidates are rare: skip 8 empty mask bytes at a time
      if (x + 8 <= w - b) std::memcpy(&eight, mask.data() + x, 8);
      if (x + 8 <= w - b && eight == 0) {
        x += 8;
        continue;
      }
      if (mask[x] && across_levels(lo, hi, x, centre[x])) refine(dogs, octave, layer, x, y, c, out);
      ++x;
    }
  }
}

}  // namespace uav::features
