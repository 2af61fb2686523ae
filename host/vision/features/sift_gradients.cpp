// sift_gradients: central differences, magnitude and a branch-free polynomial atan2.
#include "features/sift_gradients.hpp"
#include "fallback/simd_clones.hpp"

#include <algorithm>
#include <cmath>

namespace uav::features {

namespace {

constexpr float kPi = 3.14159265358979f;

// atan2(y, x) in [0, 2 pi): an odd minimax polynomial of atan on [0, 1], then folded by octant.
// Written with selects only, so the row loop vectorises (this file is compiled with
// -fno-math-errno -fno-trapping-math, which lets GCC if-convert them; results are unchanged).
inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float lo = std::min(ax, ay), hi = std::max(ax, ay);
  const float a = lo / (hi + 1e-30f), s = a * a;
  float r =
      a * (0.9998660f + s * (-0.3302995f + s * (0.1801410f + s * (-0.0851330f + s * 0.0208351f))));
  r = ay > ax ? 0.5f * kPi - r : r;
  r = x < 0 ? kPi - r : r;
  r = y < 0 ? 2 * kPi - r : r;
  return r < 2 * kPi ? r : 0.0f;
}

UAV_SIMD_CLONES void gradient_row(const float* up, const float* row, const float* down, int w,
                                  float* m, float* o) {
  auto one = [&](int x) {
    const float dx = row[std::min(x + 1, w - 1)] - row[std::max(x - 1, 0)];
    const float dy = down[x] - up[x];
    m[x] = std::sqrt(dx * dx + dy * dy);
    o[x] = fast_atan2(dy, dx);
  };
  one(0);
  for (int x = 1; x < w - 1; ++x) {
    const float dx = row[x + 1] - row[x - 1], dy = down[x] - up[x];
    m[x] = std::sqrt(dx * dx + dy * dy);
    o[x] = fast_atan2(dy, dx);
  }
  if (w > 1) one(w - 1);
}

}  // namespace

void sift_gradients(const cv::Mat& level, cv::Mat& mag, cv::Mat& ori) {
  const int w = level.cols, h = level.rows;
  mag.create(h, w, CV_32F);
  ori.create(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    gradient_row(level.ptr<float>(std::max(y - 1, 0)), level.ptr<float>(y),
                 level.ptr<float>(std::min(y + 1, h - 1)), w, mag.ptr<float>(y), ori.ptr<float>(y));
}

}  // namespace uav::features
