// mops_orientation against its definition (uav/features/mops_patch.hpp) in double, at points
// all over a level: inside (8-column blocks), at the right side (blocks shifted left), the top
// and bottom (replicated rows) and the left side (one by one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "features/mops_patch.hpp"
#include "support/test_support.hpp"

namespace uav {
namespace {

// atan2 of the Gaussian-weighted central-difference gradient, border replicate, in [0, 2 pi).
double orientation_by_definition(const cv::Mat& m, cv::Point2f p, double sigma, double& norm) {
  const int r = int(std::ceil(4 * sigma));
  const int xc = int(std::lround(p.x)), yc = int(std::lround(p.y));
  auto at = [&](int y, int x) {
    return double(m.at<float>(std::clamp(y, 0, m.rows - 1), std::clamp(x, 0, m.cols - 1)));
  };
  double gx = 0, gy = 0, wsum = 0;
  for (int y = std::max(yc - r, 0); y <= std::min(yc + r, m.rows - 1); ++y)
    for (int x = std::max(xc - r, 0); x <= std::min(xc + r, m.cols - 1); ++x) {
      const double w =
          std::exp(-((x - p.x) * (x - p.x) + (y - p.y) * (y - p.y)) / (2 * sigma * sigma));
      gx += w * (at(y, x + 1) - at(y, x - 1));
      gy += w * (at(y + 1, x) - at(y - 1, x));
      wsum += w;
    }
  norm = std::hypot(gx, gy) / wsum;
  const double t = std::atan2(gy, gx);
  return t < 0 ? t + 2 * M_PI : t;
}

TEST(MopsFallback, OrientationMatchesItsDefinitionUpToTheBorders) {
  cv::Mat level;
  testkit::scene_image({101, 67}, 5).convertTo(level, CV_32F, 1.0 / 255);
  const double sigma = 4.5;
  int checked = 0;
  for (float y = 0.3f; y < float(level.rows); y += 3.7f)
    for (float x = 0.2f; x < float(level.cols); x += 2.9f) {
      double norm = 0;
      const double want = orientation_by_definition(level, {x, y}, sigma, norm);
      if (norm < 1e-3) continue;  // direction undefined
      const float got = features::mops_orientation(level, {x, y}, sigma);
      ASSERT_GE(got, 0.0f);
      ASSERT_LT(got, float(2 * M_PI));
      double d = std::fabs(double(got) - want);
      d = std::min(d, 2 * M_PI - d);
      ASSERT_LT(d, 1e-3) << "at (" << x << ", " << y << "), gradient " << norm;
      ++checked;
    }
  EXPECT_GT(checked, 400);
}

}  // namespace
}  // namespace uav
