// KITTI odometry sequence 00, frame 0 (../shared/data/kitti_seq00, calibration from its
// SOURCE.txt): the stereo pipeline on a real street. The road ahead is ground and holds no
// obstacle within 4.5 m; with bands 2, 4.5 and 9 m the car parked on the right (about 7-8 m
// away; its box labelled by hand on the image) is one obstacle of the 9 m band.
#include <gtest/gtest.h>

#include <cmath>

#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
#include "uav/image_io.hpp"
#include "uav/stereo_detector.hpp"

namespace uav {
namespace {

StereoCalibration kitti_calibration(cv::Size size) {
  // KITTI odometry calib.txt, sequences 00-02: P0 fx = fy = 718.856, cx 607.1928, cy
  // 185.2157; P1 tx = -386.1448, baseline 386.1448 / 718.856 = 0.5372 m. Rectified.
  StereoCalibration c;
  c.left.K = cv::Matx33d(718.856, 0, 607.1928, 0, 718.856, 185.2157, 0, 0, 1);
  c.left.image_size = size;
  c.right = c.left;
  c.T = cv::Vec3d(-386.1448 / 718.856, 0, 0);
  c.rectified = true;
  return c;
}

/// Share of the pixels of `roi` that `mask` (CV_8UC1) marks.
double share(const cv::Mat& mask, cv::Rect roi) {
  return double(cv::countNonZero(mask(roi))) / roi.area();
}

TEST(Kitti, StreetFrameRoadIsGroundAndTheParkedCarIsOneObstacle) {
  UAV_DATA_OR_SKIP(left, "kitti_seq00/image_0/000000.png");
  UAV_DATA_OR_SKIP(right, "kitti_seq00/image_1/000000.png");
  const cv::Mat l = read_image_gray(left), r = read_image_gray(right);
  StereoParams p;
  p.bands_m = {2.0, 4.5, 9.0};
  StereoObstacleDetector det(testing::fallback_runtime(), kitti_calibration(l.size()), p);
  const StereoResult res = det.detect(l, r);
  ASSERT_TRUE(res.ground.has_value()) << "no ground plane on a street";
  // Seen from 6 m on (the lowest image row), the road plane 10 m ahead lies 1.2-2.0 m below
  // the camera (mounted 1.65 m above the road, KITTI setup; the street rises ahead), and it is
  // nearly level (normal within 12 degrees of the camera's down axis).
  const GroundPlane& g = *res.ground;
  EXPECT_GT(std::abs(g.normal[1]), 0.98);
  const double below_at_10m = -(g.d + g.normal[2] * 10.0) / g.normal[1];
  EXPECT_GT(below_at_10m, 1.2);
  EXPECT_LT(below_at_10m, 2.0);
  // The road ahead of the car (lower middle of the image, 5-20 m away) is ground.
  const cv::Rect road(480, 250, 260, 100);
  EXPECT_GT(share(res.ground_mask, road), 0.8);
  // No obstacle in the road corridor within 4.5 m.
  ASSERT_EQ(res.bands.size(), 3u);
  const cv::Rect corridor(380, 150, 480, 226);
  for (const auto& o : res.bands[1].obstacles)
    EXPECT_LT((o.bbox_px & corridor).area(), 0.05 * corridor.area())
        << "obstacle in the road at " << o.median_distance_m << " m";
  // The parked car: one obstacle of the 9 m band on it, at 6.5-8.5 m.
  const cv::Rect car(750, 195, 235, 145);  // by hand: bumper to roof, rear to front wheel
  int on_car = 0;
  for (const auto& o : res.bands[2].obstacles) {
    if (testing::iou(o.bbox_px, car) < 0.1) continue;
    ++on_car;
    EXPECT_GE(testing::iou(o.bbox_px, car), 0.4);
    EXPECT_GT(o.median_distance_m, 6.5);
    EXPECT_LT(o.median_distance_m, 8.5);
  }
  EXPECT_EQ(on_car, 1);
}

}  // namespace
}  // namespace uav
