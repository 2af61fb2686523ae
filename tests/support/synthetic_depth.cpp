// Synthetic depth maps (see synthetic_depth.hpp).
#include "support/synthetic_depth.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace uav::testkit {

cv::Mat synthetic_depth(const GridSize& s, unsigned seed) {
  cv::RNG rng(seed);
  const int pad_x = s.padded ? 13 : 0, pad_y = s.padded ? 6 : 0;
  cv::Mat full(s.height + pad_y, s.width + pad_x, CV_32FC1);
  for (int y = 0; y < full.rows; ++y) full.row(y).setTo(8.0 - 5.0 * y / std::max(1, full.rows - 1));
  const int w = full.cols, h = full.rows, side = std::max(2, std::min(w, h) / 4);
  for (int i = 0; i < 14; ++i) {
    const cv::Point c(rng.uniform(0, w), rng.uniform(0, h));
    const double z = rng.uniform(1.0, 8.0);
    const int r = rng.uniform(1, side);
    if (i % 2)
      cv::circle(full, c, r, cv::Scalar(z), cv::FILLED);
    else
      cv::rectangle(full, cv::Rect(c.x, c.y, r, r / 2 + 1), cv::Scalar(z), cv::FILLED);
  }
  cv::Mat noise(full.size(), CV_32FC1);
  rng.fill(noise, cv::RNG::NORMAL, 1.0, 0.02);
  full = full.mul(noise);
  for (int i = 0; i < 6; ++i)  // invalid blobs
    cv::circle(full, cv::Point(rng.uniform(0, w), rng.uniform(0, h)), rng.uniform(1, side / 2 + 2),
               cv::Scalar(0), cv::FILLED);
  const int specks = int(full.total() / 12);
  for (int i = 0; i < specks; ++i) {
    const int x = rng.uniform(0, w), y = rng.uniform(0, h);
    const int kind = rng.uniform(0, 4);
    full.at<float>(y, x) = kind == 0 ? 0.0f : kind == 1 ? 2.0f : kind == 2 ? 4.5f : 1.5f;
  }
  if (!s.padded) return full;
  return full(cv::Rect(5, 3, s.width, s.height));
}

}  // namespace uav::testkit
