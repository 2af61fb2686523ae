// refine_along_epipolar: ZNCC scan then Gauss-Newton along the epipolar line.
#include "mono/epipolar_refine.hpp"

#include <algorithm>
#include <cmath>

namespace uav::mono {

namespace {

// Integer cell and fraction of a bilinear sample at coordinate v on an axis of n pixels,
// border replicate.
struct Tap {
  int i0, i1;
  float f;
};

Tap tap(float v, int n) {
  v = std::clamp(v, 0.0f, float(n - 1));
  const int i0 = std::min(int(v), std::max(n - 2, 0));
  return {i0, std::min(i0 + 1, n - 1), v - float(i0)};
}

// Zero-mean window of `m` centred at c, samples spaced `step` (the grid is separable, so the
// taps are found once per column and per row); returns its sd (0 when flat).
float window(const cv::Mat& m, cv::Point2f c, int r, float step, std::vector<float>& w) {
  const int side = 2 * r + 1;
  Tap xs[64], ys[64];
  for (int k = 0; k < side; ++k) {
    xs[k] = tap(c.x + step * float(k - r), m.cols);
    ys[k] = tap(c.y + step * float(k - r), m.rows);
  }
  w.resize(std::size_t(side) * side);
  double sum = 0, sum2 = 0;
  for (int j = 0; j < side; ++j) {
    const float* r0 = m.ptr<float>(ys[j].i0);
    const float* r1 = m.ptr<float>(ys[j].i1);
    const float fy = ys[j].f;
    float* out = w.data() + std::size_t(j) * side;
    for (int k = 0; k < side; ++k) {
      const Tap& t = xs[k];
      const float top = r0[t.i0] + t.f * (r0[t.i1] - r0[t.i0]);
      const float bottom = r1[t.i0] + t.f * (r1[t.i1] - r1[t.i0]);
      const float v = top + fy * (bottom - top);
      out[k] = v;
      sum += v;
      sum2 += double(v) * v;
    }
  }
  const double n = double(w.size()), mean = sum / n;
  for (float& v : w) v -= float(mean);
  return float(std::sqrt(std::max(0.0, sum2 / n - mean * mean)));
}

float zncc(const std::vector<float>& t, float sd_t, const std::vector<float>& w, float sd_w) {
  if (sd_t <= 0 || sd_w <= 0) return -1;
  double s = 0;
  for (std::size_t i = 0; i < t.size(); ++i) s += double(t[i]) * w[i];
  return float(s / (double(t.size()) * sd_t * sd_w));
}

}  // namespace

std::vector<bool> refine_along_epipolar(const cv::Mat& prev, const cv::Mat& cur,
                                        const cv::Matx33f& F, const std::vector<cv::Point2f>& a,
                                        std::vector<cv::Point2f>& b,
                                        const std::vector<float>& scale,
                                        const EpipolarRefineParams& p) {
  std::vector<bool> keep(a.size(), false);
  std::vector<float> t, w, lo, hi;
  const int r = p.radius;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const cv::Vec3f l = F * cv::Vec3f(a[i].x, a[i].y, 1.0f);
    const float norm = std::hypot(l[0], l[1]);
    if (!(norm > 0)) continue;
    const cv::Point2f dir(l[1] / norm, -l[0] / norm);
    const float off = (l[0] * b[i].x + l[1] * b[i].y + l[2]) / norm;
    const cv::Point2f start = b[i] - cv::Point2f(l[0] / norm, l[1] / norm) * off;
    const float k = scale.empty() ? 1.0f : scale[i];
    const float sd_t = window(prev, a[i], r, 1.0f, t);
    if (sd_t < float(p.min_sd)) {
      b[i] = start;
      keep[i] = true;
      continue;
    }
    // Scan.
    float best = -2, best_s = 0;
    const int steps = int(std::floor(p.search_px));
    for (int j = -steps; j <= steps; ++j) {
      const float s = float(j);
      const float sd_w = window(cur, start + dir * s, r, k, w);
      const float c = zncc(t, sd_t, w, sd_w);
      if (c > best) best = c, best_s = s;
    }
    // Gauss-Newton on the gain-compensated residual along the line.
    float s = best_s;
    for (int it = 0; it < p.iterations; ++it) {
      const cv::Point2f q = start + dir * s;
      const float sd_w = window(cur, q, r, k, w);
      if (sd_w <= 0) break;
      window(cur, q + dir * 0.5f, r, k, hi);
      window(cur, q - dir * 0.5f, r, k, lo);
      const float gain = sd_w / sd_t;
      double num = 0, den = 0;
      for (std::size_t j = 0; j < t.size(); ++j) {
        const double g = double(hi[j]) - lo[j];
        const double e = double(w[j]) - gain * t[j];
        num += g * e;
        den += g * g;
      }
      if (!(den > 0)) break;
      const float step = float(std::clamp(-num / den, -1.0, 1.0));
      s += step;
      if (std::abs(step) < 0.01f) break;
    }
    if (std::abs(s) > float(p.search_px) + 0.5f) continue;
    const cv::Point2f q = start + dir * s;
    const float sd_w = window(cur, q, r, k, w);
    if (zncc(t, sd_t, w, sd_w) < float(p.min_zncc)) continue;
    b[i] = q;
    keep[i] = true;
  }
  return keep;
}

}  // namespace uav::mono
