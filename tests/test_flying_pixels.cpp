// stereo::flying_pixels_of_row against the per-pixel definition (a valid 4-neighbour inside the
// image whose inverse depth differs by more than the ratio), on random depths with holes, at
// every border and for sizes down to one pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "stereo/flying_pixels.hpp"

namespace uav {
namespace {

bool flying_at(const cv::Mat& depth, int u, int v, float ratio) {
  if (ratio <= 0) return false;
  const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
  const float z = depth.at<float>(v, u);
  for (int k = 0; k < 4; ++k) {
    const int x = u + du[k], y = v + dv[k];
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
    const float zn = depth.at<float>(y, x);
    if (zn > 0 && std::abs(z / zn - 1.0f) > ratio) return true;
  }
  return false;
}

TEST(FlyingPixels, RowFlagsMatchThePerPixelTest) {
  cv::RNG rng(1234);
  const cv::Size sizes[] = {{1, 1}, {1, 7}, {7, 1}, {2, 2}, {5, 4}, {37, 23}, {320, 9}};
  const float ratios[] = {0.0f, 0.02f, 0.1f, 0.5f, -1.0f};
  int flagged = 0, checked = 0;
  for (const cv::Size& size : sizes)
    for (float ratio : ratios) {
      cv::Mat depth(size, CV_32FC1);
      cv::randu(depth, 0.5, 3.0);
      // Holes, and depths equal to a neighbour's (a ratio of exactly 1).
      for (int i = 0; i < depth.rows * depth.cols / 4; ++i)
        depth.at<float>(rng.uniform(0, size.height), rng.uniform(0, size.width)) = 0.0f;
      if (size.width > 1) depth.at<float>(0, 1) = depth.at<float>(0, 0);
      std::vector<std::uint8_t> flags(std::size_t(size.width), 7);
      for (int v = 0; v < size.height; ++v) {
        stereo::flying_pixels_of_row(depth, v, ratio, flags.data());
        for (int u = 0; u < size.width; ++u) {
          if (!(depth.at<float>(v, u) > 0)) continue;  // flags of holes are not defined
          const bool want = flying_at(depth, u, v, ratio);
          ASSERT_EQ(flags[std::size_t(u)] != 0, want)
              << size << " ratio " << ratio << " at " << u << "," << v;
          ASSERT_LE(flags[std::size_t(u)], 1);
          flagged += want;
          ++checked;
        }
      }
    }
  EXPECT_GT(flagged, 100);  // the cases do exercise both answers
  EXPECT_GT(checked - flagged, 100);
}

TEST(FlyingPixels, KnownStepAtTheBorders) {
  // A 3x3 depth of 2 m with 4 m in its corner: the corner and its two neighbours are flying
  // at a ratio of 0.2; no pixel is at a ratio of 1.5.
  cv::Mat depth(3, 3, CV_32FC1, cv::Scalar(2.0f));
  depth.at<float>(2, 2) = 4.0f;
  std::uint8_t flags[3];
  const std::uint8_t want[3][3] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}};
  for (int v = 0; v < 3; ++v) {
    stereo::flying_pixels_of_row(depth, v, 0.2f, flags);
    for (int u = 0; u < 3; ++u) EXPECT_EQ(flags[u], want[v][u]) << u << "," << v;
    stereo::flying_pixels_of_row(depth, v, 1.5f, flags);
    for (int u = 0; u < 3; ++u) EXPECT_EQ(flags[u], 0) << u << "," << v;
  }
}

}  // namespace
}  // namespace uav
