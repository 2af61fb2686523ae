// disparity_noise_px: the median absolute second difference of smooth, spaced row triplets.
#include "disparity_noise.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "uav/error.hpp"

namespace uav::stereo {

double disparity_noise_px(const cv::Mat& d16, int spacing_px, int row_step, int min_samples) {
  if (d16.type() != CV_16SC1)
    throw Error(ErrorCode::InvalidArgument, "disparity_noise_px: disparity must be CV_16SC1");
  if (spacing_px < 1 || row_step < 1 || min_samples < 1)
    throw Error(ErrorCode::InvalidArgument,
                "disparity_noise_px: spacing_px, row_step and min_samples must be >= 1");
  // |s| in 1/16 px; the samples of a smooth triplet lie within 16 of each other, so |s| <= 32.
  constexpr int kBins = 64;
  std::array<std::int64_t, kBins> hist{};
  std::int64_t n = 0;
  for (int y = 0; y < d16.rows; y += row_step) {
    const std::int16_t* d = d16.ptr<std::int16_t>(y);
    const int k = spacing_px;
    for (int x = k; x + k < d16.cols; ++x) {
      const int a = d[x - k], b = d[x], c = d[x + k];
      if (a <= 0 || b <= 0 || c <= 0) continue;
      if (std::abs(c - a) > 16 || std::abs(b - a) > 16 || std::abs(c - b) > 16) continue;
      ++hist[std::abs(a - 2 * b + c)];
      ++n;
    }
  }
  if (n < min_samples) return std::numeric_limits<double>::quiet_NaN();
  // Median of |s| with linear interpolation inside its bin (|s| is an integer in 1/16 px).
  std::int64_t below = 0;
  int bin = 0;
  while (below + hist[bin] < (n + 1) / 2) below += hist[bin++];
  const double frac = hist[bin] > 0 ? (0.5 * n - below) / double(hist[bin]) : 0.0;
  const double median_abs = (std::max(0.0, bin - 0.5 + frac)) / 16.0;
  return 1.4826 * median_abs / std::sqrt(6.0);
}

}  // namespace uav::stereo
