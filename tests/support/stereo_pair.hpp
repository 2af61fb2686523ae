// Synthetic rectified pairs with known disparity strips, for sad_disparity tests and benchmarks.
#pragma once
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "support/test_support.hpp"

namespace uav::testkit {

/// Left and right views of one random textured plane per vertical strip.
struct StereoPair {
  cv::Mat left, right;  ///< CV_8UC1 (ROIs of larger buffers when the size is padded)
};

/// The right view is the left one shifted: right(x, y) = base(x + d(x)) and
/// left(x, y) = base(x), with d(x) = strip_disparity[k] on the k-th of equal vertical strips
/// of the right view. A left pixel whose match x - d lies inside a strip of its disparity d
/// (away from the strip edges) has true disparity d. `noise` adds uniform +-noise to the
/// right view; `blur` smooths the texture (sigma in pixels, 0 = none).
inline StereoPair stereo_pair(const GridSize& s, unsigned seed, const std::vector<int>& strip_disp,
                              int noise = 0, double blur = 0.8) {
  const int dlo = std::min(0, *std::min_element(strip_disp.begin(), strip_disp.end()));
  const int dhi = std::max(0, *std::max_element(strip_disp.begin(), strip_disp.end()));
  cv::Mat base = random_image({s.width + dhi - dlo, s.height, false}, CV_8UC1, seed);
  if (blur > 0) cv::GaussianBlur(base, base, cv::Size(5, 5), blur, blur, cv::BORDER_REPLICATE);
  const int pad_x = s.padded ? 7 : 0, pad_y = s.padded ? 3 : 0;
  cv::Mat lbuf(s.height + 2 * pad_y, s.width + 2 * pad_x, CV_8UC1, cv::Scalar(0));
  cv::Mat rbuf = lbuf.clone();
  cv::Mat left = lbuf(cv::Rect(pad_x, pad_y, s.width, s.height));
  cv::Mat right = rbuf(cv::Rect(pad_x, pad_y, s.width, s.height));
  const int nstrip = int(strip_disp.size());
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      left.at<uchar>(y, x) = base.at<uchar>(y, x - dlo);
      const int d = strip_disp[std::min(nstrip - 1, x * nstrip / std::max(1, s.width))];
      right.at<uchar>(y, x) = base.at<uchar>(y, x + d - dlo);
    }
  if (noise > 0) {
    cv::Mat n(s.height, s.width, CV_16SC1);
    cv::RNG(seed + 1).fill(n, cv::RNG::UNIFORM, -noise, noise + 1);
    cv::Mat r16;
    right.convertTo(r16, CV_16SC1);
    r16 += n;
    r16.convertTo(right, CV_8UC1);  // saturates; writes into the ROI
  }
  return {left, right};
}

}  // namespace uav::testkit
