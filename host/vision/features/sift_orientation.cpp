// sift_orientations: Gaussian-weighted histogram over a circular window, smoothing, peaks.
#include "features/sift_orientation.hpp"
#include "fallback/simd_clones.hpp"

#include <algorithm>
#include <cmath>

namespace uav::features {

namespace {

constexpr float kTwoPi = 6.28318530717959f;
constexpr float kWindowFactor = 1.5f;  // Gaussian window sigma = 1.5 x keypoint scale
constexpr float kRadiusSigmas = 3.0f;  // window radius, in window sigmas
constexpr float kPeakRatio = 0.8f;
constexpr int kMaxRadius = 64;
constexpr int kMaxRow = 2 * kMaxRadius + 1;

// Circular (1 2 1) / 4 smoothing of the histogram.
void smooth(float* h) {
  constexpr int n = kSiftOrientationBins;
  float t[n];
  for (int i = 0; i < n; ++i)
    t[i] = 0.25f * h[(i + n - 1) % n] + 0.5f * h[i] + 0.25f * h[(i + 1) % n];
  std::copy(t, t + n, h);
}

// One row of the window (vectorised; this file is compiled with -fno-math-errno
// -fno-trapping-math): each sample's lower bin and its two linear weights, zero weight
// outside the circle. wx[i - i0] is column i's Gaussian weight.
UAV_SIMD_CLONES void row_votes(const float* m, const float* o, const float* wx, int i0, int i1,
                               int xi, float dy2, float r2, float wy, int* bin, float* w0,
                               float* w1) {
  constexpr int n = kSiftOrientationBins;
  const float to_bin = n / kTwoPi;
  for (int i = i0; i <= i1; ++i) {
    const float b = o[i] * to_bin;
    const int b0 = std::min(int(b), n - 1);
    const float f = b - float(b0);
    const float dx = float(i - xi);
    const float wm = m[i] * wx[i - i0] * wy;
    const float wgt = dx * dx + dy2 <= r2 ? wm : 0.0f;
    const int k = i - i0;
    bin[k] = b0;
    w0[k] = wgt * (1 - f);
    w1[k] = wgt * f;
  }
}

}  // namespace

int sift_orientations(const cv::Mat& mag, const cv::Mat& ori, float x, float y, float sigma,
                      float* angles) {
  constexpr int n = kSiftOrientationBins;
  const float sw = kWindowFactor * sigma;
  const int radius = std::min(kMaxRadius, int(std::lround(kRadiusSigmas * sw)));
  const int xi = int(std::lround(x)), yi = int(std::lround(y));
  const int x0 = std::max(xi - radius, 0), x1 = std::min(xi + radius, mag.cols - 1);
  const int y0 = std::max(yi - radius, 0), y1 = std::min(yi + radius, mag.rows - 1);
  if (x0 > x1 || y0 > y1) return 0;
  // Separable Gaussian weights about the sub-pixel position.
  const float k = -1.0f / (2 * sw * sw);
  float wx[kMaxRow];  // wx[i - x0] for columns i in x0..x1
  for (int i = x0; i <= x1; ++i) wx[i - x0] = std::exp(k * (i - x) * (i - x));
  const float r2 = float(radius * radius) + 0.5f;
  // Bins 0..n (n folds onto 0: the upper neighbour of bin n - 1).
  float hist[n + 1] = {};
  int bin[kMaxRow];
  float w0[kMaxRow], w1[kMaxRow];
  for (int j = y0; j <= y1; ++j) {
    const float dy = float(j - yi);
    row_votes(mag.ptr<float>(j), ori.ptr<float>(j), wx, x0, x1, xi, dy * dy, r2,
              std::exp(k * (float(j) - y) * (float(j) - y)), bin, w0, w1);
    for (int t = 0; t <= x1 - x0; ++t) {
      hist[bin[t]] += w0[t];
      hist[bin[t] + 1] += w1[t];
    }
  }
  hist[0] += hist[n];
  smooth(hist);
  smooth(hist);
  const int top = int(std::max_element(hist, hist + n) - hist);
  if (!(hist[top] > 0)) return 0;
  int count = 0;
  auto add_peak = [&](int i) {
    const float l = hist[(i + n - 1) % n], c = hist[i], r = hist[(i + 1) % n];
    const float denom = l - 2 * c + r;
    const float d = denom < 0 ? 0.5f * (l - r) / denom : 0.0f;
    float a = (float(i) + d) * (kTwoPi / n);
    a = a < 0 ? a + kTwoPi : (a >= kTwoPi ? a - kTwoPi : a);
    angles[count++] = a;
  };
  add_peak(top);
  const float level = kPeakRatio * hist[top];
  for (int i = 0; i < n; ++i) {
    if (i == top) continue;
    const float c = hist[i];
    if (c >= level && c > hist[(i + n - 1) % n] && c > hist[(i + 1) % n]) add_peak(i);
  }
  return count;
}

}  // namespace uav::features
