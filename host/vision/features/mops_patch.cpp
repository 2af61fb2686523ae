// MOPS per-point steps: quadratic peak fit, blurred-gradient orientation, rotated 8 x 8 patch.
#include "features/mops_patch.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "fallback/simd_clones.hpp"
#include "util/float_lanes.hpp"

namespace uav::features {

namespace {
constexpr int kGrid = 8;
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

cv::Point2f mops_subpixel_peak(const cv::Mat& strength, int x, int y) {
  const float* a = strength.ptr<float>(y - 1);
  const float* c = strength.ptr<float>(y);
  const float* b = strength.ptr<float>(y + 1);
  const double v = c[x];
  const double gx = 0.5 * (double(c[x + 1]) - c[x - 1]), gy = 0.5 * (double(b[x]) - a[x]);
  const double hxx = double(c[x + 1]) + c[x - 1] - 2 * v;
  const double hyy = double(b[x]) + a[x] - 2 * v;
  const double hxy = 0.25 * ((double(b[x + 1]) - b[x - 1]) - (double(a[x + 1]) - a[x - 1]));
  const double det = hxx * hyy - hxy * hxy;
  const cv::Point2f pixel{float(x), float(y)};
  if (!(hxx < 0 && det > 0)) return pixel;
  const double dx = -(hyy * gx - hxy * gy) / det, dy = -(hxx * gy - hxy * gx) / det;
  if (!(std::fabs(dx) <= 1 && std::fabs(dy) <= 1)) return pixel;
  return {float(x + dx), float(y + dy)};
}

float bilinear_replicate(const cv::Mat& img, float x, float y) {
  const float xc = std::clamp(x, 0.0f, float(img.cols - 1));
  const float yc = std::clamp(y, 0.0f, float(img.rows - 1));
  const int x0 = std::min(int(xc), img.cols - 1), y0 = std::min(int(yc), img.rows - 1);
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const float fx = xc - float(x0), fy = yc - float(y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y1);
  const float top = r0[x0] + fx * (r0[x1] - r0[x0]);
  const float bottom = r1[x0] + fx * (r1[x1] - r1[x0]);
  return top + fy * (bottom - top);
}

namespace {

// w[i - i0] = exp(k (i - c)^2) for i = i0..i1, by the recurrence w(i + 1) = w(i) q(i),
// q(i + 1) = q(i) exp(2 k): three exponentials per axis.
void gauss_weights(int i0, int i1, double c, double k, float* w) {
  const double d = i0 - c, q2 = std::exp(2 * k);
  double v = std::exp(k * d * d), q = std::exp(k * (2 * d + 1));
  for (int i = i0; i <= i1; ++i) {
    w[i - i0] = float(v);
    v *= q;
    q *= q2;
  }
}

typedef float Lanes8 __attribute__((vector_size(8 * sizeof(float))));

// Sum over the window's rows y0..y1 of wy[j] * (sum over its columns of wx * the central
// difference), 8 columns at a time: columns x0 .. x0 + 8 n - 1 (wx zero outside the window)
// and their left and right neighbours inside the level; the row above the first and below the
// last replicated, as in the one-by-one sum.
UAV_SIMD_CLONES void blurred_gradient8(const cv::Mat& level, int x0, int n, int y0, int y1,
                                       const float* wx, const float* wy, double& gx, double& gy) {
  for (int j = y0; j <= y1; ++j) {
    const float* up = level.ptr<float>(std::max(j - 1, 0)) + x0;
    const float* row = level.ptr<float>(j) + x0;
    const float* down = level.ptr<float>(std::min(j + 1, level.rows - 1)) + x0;
    Lanes8 vx{}, vy{};
    for (int i = 0; i < 8 * n; i += 8) {
      Lanes8 w, l, r, u, d;
      std::memcpy(&w, wx + i, sizeof w);
      std::memcpy(&l, row + i - 1, sizeof l);
      std::memcpy(&r, row + i + 1, sizeof r);
      std::memcpy(&u, up + i, sizeof u);
      std::memcpy(&d, down + i, sizeof d);
      vx += w * (r - l);
      vy += w * (d - u);
    }
    float sx = 0, sy = 0;
    for (int l = 0; l < 8; ++l) {
      sx += vx[l];
      sy += vy[l];
    }
    gx += double(wy[j - y0]) * sx;
    gy += double(wy[j - y0]) * sy;
  }
}

}  // namespace

UAV_SIMD_CLONES float mops_orientation(const cv::Mat& level, cv::Point2f p, double sigma_o) {
  // grad (G_sigma_o * P) at p = sum_q G_sigma_o(p - q) grad P(q): the blurred gradient,
  // evaluated only where it is needed. Window +-4 sigma (gaussian_ksize's reach). A window
  // whose columns' central differences lie inside the level runs 8 columns at a time (blocks
  // padded with zero weights, shifted left where they would pass the level's right side); one
  // at the left or right side one by one (4 at a time where its rows are inside).
  using util::FloatLanes;
  using util::load_lanes;
  const int r = int(std::ceil(4 * sigma_o));
  const int xc = int(std::lround(p.x)), yc = int(std::lround(p.y));
  const int x0 = std::max(xc - r, 0), x1 = std::min(xc + r, level.cols - 1);
  const int y0 = std::max(yc - r, 0), y1 = std::min(yc + r, level.rows - 1);
  const double k = -1.0 / (2 * sigma_o * sigma_o);
  const int nx = x1 - x0 + 1, n8 = (nx + 7) / 8;
  // The 8-column blocks start at xs <= x0 so that they end inside the level (zero weights on
  // the columns that are not the window's).
  const int xs = std::min(x0, level.cols - 1 - 8 * n8);
  std::vector<float> weights(std::size_t(8 * n8 + y1 - y0 + 1), 0.0f);
  const bool wide = xs >= 1 && x1 <= level.cols - 2;
  float* wx = weights.data() + (wide ? x0 - xs : 0);
  float* wy = weights.data() + 8 * n8;
  gauss_weights(x0, x1, p.x, k, wx);
  gauss_weights(y0, y1, p.y, k, wy);
  double gx = 0, gy = 0;
  if (wide) {
    blurred_gradient8(level, xs, n8, y0, y1, weights.data(), wy, gx, gy);
  } else {
    const bool inside = x0 >= 1 && x1 <= level.cols - 2 && y0 >= 1 && y1 <= level.rows - 2;
    for (int j = y0; j <= y1; ++j) {
      const float* up = level.ptr<float>(std::max(j - 1, 0));
      const float* row = level.ptr<float>(j);
      const float* down = level.ptr<float>(std::min(j + 1, level.rows - 1));
      float sx = 0, sy = 0;
      int i = x0;
      if (inside) {
        FloatLanes vx{}, vy{};
        for (; i + util::kFloatLanes <= x1 + 1; i += util::kFloatLanes) {
          const FloatLanes w = load_lanes(wx + i - x0);
          vx += w * (load_lanes(row + i + 1) - load_lanes(row + i - 1));
          vy += w * (load_lanes(down + i) - load_lanes(up + i));
        }
        sx = util::lane_sum(vx);
        sy = util::lane_sum(vy);
      }
      for (; i <= x1; ++i) {
        const float dx = row[std::min(i + 1, level.cols - 1)] - row[std::max(i - 1, 0)];
        const float dy = down[i] - up[i];
        sx += wx[i - x0] * dx;
        sy += wx[i - x0] * dy;
      }
      gx += double(wy[j - y0]) * sx;
      gy += double(wy[j - y0]) * sy;
    }
  }
  if (gx == 0 && gy == 0) return 0;
  double t = std::atan2(gy, gx);
  if (t < 0) t += kTwoPi;
  return t >= kTwoPi ? 0.0f : float(t);
}

bool mops_descriptor(const cv::Mat& blurred, cv::Point2f p, float theta, float spacing,
                     float min_sd, float* out) {
  const float c = std::cos(theta), s = std::sin(theta);
  // Every sample lies within reach of p: a patch whose cells are all inside takes the
  // bilinear taps without the border clamps (the same values).
  const float reach = spacing * 3.5f * 1.4143f + 1;
  const bool inside = p.x - reach >= 0 && p.y - reach >= 0 &&
                      p.x + reach <= float(blurred.cols - 1) &&
                      p.y + reach <= float(blurred.rows - 1);
  double sum = 0;
  for (int r = 0; r < kGrid; ++r)
    for (int col = 0; col < kGrid; ++col) {
      const float u = spacing * (float(col) - 3.5f), v = spacing * (float(r) - 3.5f);
      const float x = p.x + c * u - s * v, y = p.y + s * u + c * v;
      float v0;
      if (inside) {
        const int x0 = int(x), y0 = int(y);
        const float fx = x - float(x0), fy = y - float(y0);
        const float* r0 = blurred.ptr<float>(y0) + x0;
        const float* r1 = blurred.ptr<float>(y0 + 1) + x0;
        const float top = r0[0] + fx * (r0[1] - r0[0]);
        const float bottom = r1[0] + fx * (r1[1] - r1[0]);
        v0 = top + fy * (bottom - top);
      } else {
        v0 = bilinear_replicate(blurred, x, y);
      }
      out[r * kGrid + col] = v0;
      sum += v0;
    }
  constexpr int n = kGrid * kGrid;
  const double mean = sum / n;
  double ss = 0;
  for (int i = 0; i < n; ++i) ss += (out[i] - mean) * (out[i] - mean);
  const double sd = std::sqrt(ss / n);
  if (!(sd >= min_sd)) return false;
  for (int i = 0; i < n; ++i) out[i] = float((out[i] - mean) / sd);
  return true;
}

}  // namespace uav::features
