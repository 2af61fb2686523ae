// The sweeps' projection against its plain definition: the scalar formula's pixels and
// offsets, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mono/sweep_projection.hpp"

namespace uav::mono {
namespace {

TEST(SweepProjection, PixelsAreThoseOfTheScalarFormula) {
  PinholeCamera cam;
  cam.K = cv::Matx33d(448, 0, 319.5, 0, 448, 239.5, 0, 0, 1);
  const cv::Matx33d R(0.995, -0.0998, 0, 0.0998, 0.995, 0, 0, 0, 1);
  const cv::Vec3d t(0.3, -0.05, -0.4);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<cv::Point3d> rays;
  for (int i = 0; i < 1003; ++i) rays.emplace_back(u(rng), 0.8 * u(rng), 1.0);
  const TurnedRays turned = turned_rays(rays, R);
  const cv::Mat image(480, 640, CV_8UC1);
  std::vector<float> qx, qy;
  std::vector<int> offset;
  long inside = 0, behind = 0;
  for (double z : {0.2, 0.41, 0.5, 1.7, 6.0, 39.0}) {
    project_at_depth(turned, z, t, cam, qx, qy);
    pixels_at_depth(turned, z, t, cam, image.size(), int(image.step), offset);
    ASSERT_EQ(qx.size(), rays.size());
    ASSERT_EQ(offset.size(), rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const cv::Vec3d p = R * cv::Vec3d(rays[i].x, rays[i].y, 1.0) * z + t;
      const double iz = 1.0 / p[2];
      float ex = float(448 * p[0] * iz + 319.5), ey = float(448 * p[1] * iz + 239.5);
      if (p[2] < 0.05) ex = ey = -1;
      behind += p[2] < 0.05;
      EXPECT_EQ(qx[i], ex) << i << " at " << z;
      EXPECT_EQ(qy[i], ey) << i << " at " << z;
      const int x = int(std::floor(ex + 0.5f)), y = int(std::floor(ey + 0.5f));
      const bool in = x >= 0 && y >= 0 && x < image.cols && y < image.rows;
      inside += in;
      EXPECT_EQ(offset[i], in ? y * int(image.step) + x : -1) << i << " at " << z;
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(behind, 100);
}

}  // namespace
}  // namespace uav::mono
