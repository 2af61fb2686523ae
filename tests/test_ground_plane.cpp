// Ground plane fit and mask on constructed depth maps: a level box top does not pass for the
// ground, and the feet of vertical faces are not ground.
#include <gtest/gtest.h>

#include <cmath>

#include "stereo/ground_plane.hpp"

namespace uav::stereo {
namespace {

const Pinhole kCam{200, 200, 160, 120};
constexpr double kHeight = 1.2;  // camera above the ground, metres (y points down)
constexpr double kHalf = 2.0, kBack = 7.0, kTop = 0.2, kFront = 3.0;

// Depth (z) of the first hit of the ray through (u, v): the ground y = kHeight and, when
// `box` is set, a wide low box x in [-kHalf, kHalf], z in [kFront, kBack], top at y = kTop
// (1 m tall): its top is a large level face; RANSAC by inliers alone took a plane tilted
// 19 degrees through it and the ground beyond.
cv::Mat scene_depth(bool box) {
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const cv::Vec3d r = kCam.ray(u, v);
      double z = r[1] > 1e-6 ? kHeight / r[1] : 0;
      if (box) {
        // Front face z = 2, then the top face.
        const double xf = kFront * r[0], yf = kFront * r[1];
        if (std::abs(xf) <= kHalf && yf >= kTop && yf <= kHeight) z = kFront;
        if (r[1] > 1e-6) {
          const double zt = kTop / r[1];
          if (zt >= kFront && zt <= kBack && std::abs(zt * r[0]) <= kHalf) z = zt;
        }
      }
      if (z > 0 && z < 30) depth.at<float>(v, u) = float(z);
    }
  return depth;
}

TEST(GroundPlaneFallback, LevelBoxTopIsNotTheGround) {
  const cv::Mat depth = scene_depth(true);
  const auto g = fit_ground_plane(depth, kCam, 0.12);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->d, kHeight, 0.05);
  EXPECT_NEAR(-g->normal[1], 1.0, 0.01);
}

TEST(GroundPlaneFallback, OpenGroundIsFound) {
  const auto g = fit_ground_plane(scene_depth(false), kCam, 0.12);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->d, kHeight, 0.02);
}

TEST(GroundPlaneFallback, FeetOfAVerticalFaceAreNotGround) {
  const cv::Mat depth = scene_depth(true);
  GroundPlane g;
  g.normal = cv::Vec3d(0, -1, 0);
  g.d = kHeight;
  cv::Mat mask = ground_mask(depth, kCam, g, 0.12);
  // The face's lowest rows (within the 0.18 m tolerance at 3 m) read as ground by height.
  const int u = 160, foot = 120 + int(200 * kHeight / kFront) - 1;  // last face row (199)
  ASSERT_EQ(mask.at<uchar>(foot, u), 255);
  reclaim_vertical_faces(depth, mask);
  EXPECT_EQ(mask.at<uchar>(foot, u), 0);
  // Open ground beside the box stays ground.
  EXPECT_EQ(mask.at<uchar>(200, 10), 255);
  EXPECT_EQ(mask.at<uchar>(239, 10), 255);
}

TEST(GroundPlaneFallback, ReclaimStopsWhereTheGroundFallsAway) {
  // One column: a face at z = 2 (rows 0..9), then ground with depth falling 5 % per row.
  cv::Mat depth(20, 1, CV_32FC1), mask(20, 1, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 10; ++v) depth.at<float>(v) = 2.0f;
  for (int v = 10; v < 20; ++v) depth.at<float>(v) = float(2.0 * std::pow(0.95, v - 9));
  mask.rowRange(8, 20).setTo(255);  // the face's feet (rows 8, 9) and the ground
  reclaim_vertical_faces(depth, mask);
  EXPECT_EQ(mask.at<uchar>(8), 0);
  EXPECT_EQ(mask.at<uchar>(9), 0);
  for (int v = 10; v < 20; ++v) EXPECT_EQ(mask.at<uchar>(v), 255) << "row " << v;
}

}  // namespace
}  // namespace uav::stereo
