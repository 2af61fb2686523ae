// refine_along_epipolar: ZNCC scan then Gauss-Newton along the epipolar line. The windows are
// sampled row by row (the vertical interpolation over the row's span, then the horizontal
// taps) and reduced 4 lanes at a time (util/float_lanes.hpp).
#include "mono/epipolar_refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fallback/simd_clones.hpp"
#include "util/float_lanes.hpp"
#include "util/parallel_tasks.hpp"

namespace uav::mono {

namespace {

using util::dot_lanes;
using util::FloatLanes;
using util::lane_sum;
using util::load_lanes;
constexpr int kLanes = util::kFloatLanes;
constexpr float kGradientMove = 0.25f;  // px along the line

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

int padded(int n) {
  return (n + kLanes - 1) / kLanes * kLanes;
}

typedef float Lanes8 __attribute__((vector_size(8 * sizeof(float))));

// out[x] = a[x] + f[x] (b[x] - a[x]) for x in [0, n) (f[x] = f0 when f is null), 8 lanes, then
// 4, then one at a time: each value the same as the one-at-a-time loop's.
inline __attribute__((always_inline)) void lerp(const float* a, const float* b, const float* f,
                                                float f0, int n, float* out) {
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    Lanes8 u, v, g;
    std::memcpy(&u, a + x, sizeof u);
    std::memcpy(&v, b + x, sizeof v);
    if (f)
      std::memcpy(&g, f + x, sizeof g);
    else
      g = Lanes8{f0, f0, f0, f0, f0, f0, f0, f0};
    v = u + g * (v - u);
    std::memcpy(out + x, &v, sizeof v);
  }
  for (; x + kLanes <= n; x += kLanes) {
    const FloatLanes u = load_lanes(a + x), d = load_lanes(b + x) - u;
    util::store_lanes(out + x, f ? u + load_lanes(f + x) * d : u + f0 * d);
  }
  for (; x < n; ++x) out[x] = a[x] + (f ? f[x] : f0) * (b[x] - a[x]);
}

// Zero-mean window of `m` centred at c, samples spaced `step` (the grid is separable: the
// column taps are found once, each row is interpolated vertically over the columns it spans,
// then horizontally), written to w[0, side^2) with zeros up to the next multiple of kLanes;
// returns its sd (0 when flat).
UAV_SIMD_CLONES float window(const cv::Mat& m, cv::Point2f c, int r, float step,
                             std::vector<float>& w, std::vector<float>& span) {
  const int side = 2 * r + 1, n = side * side, np = padded(n);
  // The column taps relative to the span's first column (taps ascend with k); `unit` when
  // they are consecutive columns (then the horizontal pass reads the span in order).
  int i0[64] = {}, i1[64] = {};
  float fx[64];
  bool unit = true;
  for (int k = 0; k < side; ++k) {
    const Tap t = tap(c.x + step * float(k - r), m.cols);
    i0[k] = t.i0;
    i1[k] = t.i1;
    fx[k] = t.f;
  }
  const int x_lo = i0[0], width = i1[side - 1] - x_lo + 1;
  for (int k = 0; k < side; ++k) {
    i0[k] -= x_lo;
    i1[k] -= x_lo;
    unit = unit && i0[k] == k && i1[k] == k + 1;
  }
  span.resize(std::size_t(padded(width)));
  w.resize(std::size_t(np));
  std::fill(w.begin() + n, w.end(), 0.0f);
  for (int j = 0; j < side; ++j) {
    const Tap ty = tap(c.y + step * float(j - r), m.rows);
    const float* r0 = m.ptr<float>(ty.i0) + x_lo;
    const float* r1 = m.ptr<float>(ty.i1) + x_lo;
    lerp(r0, r1, nullptr, ty.f, width, span.data());
    float* out = w.data() + std::size_t(j) * side;
    const float* sp = span.data();
    if (unit) {
      lerp(sp, sp + 1, fx, 0.0f, side, out);
    } else {
      for (int k = 0; k < side; ++k) {
        const float a = sp[i0[k]], b = sp[i1[k]];
        out[k] = a + fx[k] * (b - a);
      }
    }
  }
  FloatLanes acc{};
  for (int i = 0; i < np; i += kLanes) acc += load_lanes(w.data() + i);
  const float mean = lane_sum(acc) / float(n);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    Lanes8 v;
    std::memcpy(&v, w.data() + i, sizeof v);
    v -= mean;
    std::memcpy(w.data() + i, &v, sizeof v);
  }
  for (; i < n; ++i) w[i] -= mean;
  return std::sqrt(std::max(0.0f, dot_lanes(w.data(), w.data(), np) / float(n)));
}

float zncc(const std::vector<float>& t, float sd_t, const std::vector<float>& w, float sd_w,
           int n) {
  if (sd_t <= 0 || sd_w <= 0) return -1;
  return dot_lanes(t.data(), w.data(), int(t.size())) / (float(n) * sd_t * sd_w);
}

// Matches [i0, i1) of refine_along_epipolar; keep[i] = 1 where kept.
void refine_range(const cv::Mat& prev, const cv::Mat& cur, const cv::Matx33f& F,
                  const std::vector<cv::Point2f>& a, std::vector<cv::Point2f>& b,
                  const std::vector<float>& scale, const EpipolarRefineParams& p, std::size_t i0,
                  std::size_t i1, std::vector<char>& keep) {
  std::vector<float> span, t, w, lo, hi, zn;  // span: one window row's vertical pass
  const int r = p.radius, n = (2 * r + 1) * (2 * r + 1), np = padded(n);
  for (std::size_t i = i0; i < i1; ++i) {
    const cv::Vec3f l = F * cv::Vec3f(a[i].x, a[i].y, 1.0f);
    const float norm = std::hypot(l[0], l[1]);
    if (!(norm > 0)) continue;
    const cv::Point2f dir(l[1] / norm, -l[0] / norm);
    const float off = (l[0] * b[i].x + l[1] * b[i].y + l[2]) / norm;
    const cv::Point2f start = b[i] - cv::Point2f(l[0] / norm, l[1] / norm) * off;
    const float k = scale.empty() ? 1.0f : scale[i];
    const float sd_t = window(prev, a[i], r, 1.0f, t, span);
    if (sd_t < float(p.min_sd)) {
      b[i] = start;
      keep[i] = true;
      continue;
    }
    // Scan: 1 px steps from the start towards higher correlation, to the nearest local
    // maximum within +-search_px, then the vertex of the parabola through it and its
    // neighbours.
    const int steps = int(std::floor(p.search_px));
    zn.assign(std::size_t(2 * steps + 1), NAN);
    auto score = [&](int j) {
      const float sd = window(cur, start + dir * float(j), r, k, w, span);
      return zn[std::size_t(j + steps)] = zncc(t, sd_t, w, sd, n);
    };
    float best = score(0);
    int best_s = 0;
    for (int side : {1, -1}) {
      for (int j = side; std::abs(j) <= steps; j += side) {
        const float c = score(j);
        if (!(c > best)) break;
        best = c, best_s = j;
      }
      if (best_s != 0) break;  // climbed this way: the other side is lower
    }
    float s = float(best_s);
    if (std::abs(best_s) < steps) {
      const float cm = zn[std::size_t(best_s - 1 + steps)],
                  cp = zn[std::size_t(best_s + 1 + steps)];
      const float curv = cm - 2 * best + cp;
      if (curv < 0) s += std::clamp(0.5f * (cm - cp) / curv, -0.5f, 0.5f);
    }
    // Gauss-Newton on the gain-compensated residual along the line; its gradient (central
    // differences +-0.5 px along the line) is taken again only where s moved more than
    // kGradientMove px from where it was last taken.
    float s_grad = NAN, dd = 0, sd_w = 0, c_at = -1;
    bool converged = false;
    for (int it = 0; it < p.iterations; ++it) {
      const cv::Point2f q = start + dir * s;
      if (!(std::abs(s - s_grad) <= kGradientMove)) {
        window(cur, q + dir * 0.5f, r, k, hi, span);
        window(cur, q - dir * 0.5f, r, k, lo, span);
        FloatLanes den{};
        for (int j = 0; j < np; j += kLanes) {
          const FloatLanes g = load_lanes(hi.data() + j) - load_lanes(lo.data() + j);
          util::store_lanes(hi.data() + j, g);
          den += g * g;
        }
        dd = lane_sum(den);
        s_grad = s;
      }
      sd_w = window(cur, q, r, k, w, span);
      if (sd_w <= 0 || !(dd > 0)) break;
      c_at = zncc(t, sd_t, w, sd_w, n);
      const float gain = sd_w / sd_t;
      FloatLanes num{};
      for (int j = 0; j < np; j += kLanes)
        num += load_lanes(hi.data() + j) *
               (load_lanes(w.data() + j) - gain * load_lanes(t.data() + j));
      const float step = std::clamp(-lane_sum(num) / dd, -1.0f, 1.0f);
      s += step;
      if (std::abs(step) < 0.01f) {
        converged = true;  // c_at was taken within 0.01 px of s
        break;
      }
    }
    if (std::abs(s) > float(p.search_px) + 0.5f) continue;
    const cv::Point2f q = start + dir * s;
    if (!converged) c_at = zncc(t, sd_t, w, window(cur, q, r, k, w, span), n);
    if (c_at < float(p.min_zncc)) continue;
    b[i] = q;
    keep[i] = true;
  }
}

// Matches per task of refine_along_epipolar's threads.
constexpr std::size_t kMatchesPerTask = 64;

}  // namespace

std::vector<bool> refine_along_epipolar(const cv::Mat& prev, const cv::Mat& cur,
                                        const cv::Matx33f& F, const std::vector<cv::Point2f>& a,
                                        std::vector<cv::Point2f>& b,
                                        const std::vector<float>& scale,
                                        const EpipolarRefineParams& p) {
  // Each match is refined on its own: tasks of consecutive matches, on the threads the
  // caller's budget gives (one while the other branch runs, both once it has ended).
  std::vector<char> keep(a.size(), 0);
  const int tasks = int((a.size() + kMatchesPerTask - 1) / kMatchesPerTask);
  util::parallel_tasks(tasks, [&](int k) {
    const std::size_t i0 = std::size_t(k) * kMatchesPerTask;
    refine_range(prev, cur, F, a, b, scale, p, i0, std::min(a.size(), i0 + kMatchesPerTask), keep);
  });
  return std::vector<bool>(keep.begin(), keep.end());
}

}  // namespace uav::mono
