// KITTI odometry sequence 00, frames 0-1 (../shared/data/kitti_seq00, calibration from its
// SOURCE.txt): the stereo pipeline on a real street (the road ahead is ground and holds no
// obstacle within 4.5 m; with bands 2, 4.5 and 9 m the car parked on the right, about 7-8 m
// away, its box labelled by hand on the image, is one obstacle of the 9 m band), and the
// monocular pipeline on frames 0 and 1 with the KITTI poses checked against frame 0's stereo
// depth: two pipelines checking each other on real images.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/json_files.hpp"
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
  p.bands.distances_m = {2.0, 4.5, 9.0};
  StereoObstacleDetector det(testkit::fallback_runtime(), kitti_calibration(l.size()), p);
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
    if (testkit::iou(o.bbox_px, car) < 0.1) continue;
    ++on_car;
    EXPECT_GE(testkit::iou(o.bbox_px, car), 0.4);
    EXPECT_GT(o.median_distance_m, 6.5);
    EXPECT_LT(o.median_distance_m, 8.5);
  }
  EXPECT_EQ(on_car, 1);
}

/// KITTI pose row i (3x4 [R|t], camera i in the frame-0 camera frame) as TUM lines 0..n-1.
std::string tum_from_kitti(const std::string& path, int n) {
  std::ifstream in(path);
  std::ostringstream out;
  out.precision(12);
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    for (int row = 0; row < 3; ++row) in >> r(row, 0) >> r(row, 1) >> r(row, 2) >> t[row];
    const Eigen::Quaterniond q(r);
    out << i << " " << t.x() << " " << t.y() << " " << t.z() << " " << q.x() << " " << q.y() << " "
        << q.z() << " " << q.w() << "\n";
  }
  return out.str();
}

// The rectified rig written as the help says, "fx cx cy baseline" without an image size: the
// size comes from the frames (1241x376), and the pair runs through `uavision stereo`.
TEST(Kitti, SizelessRectifiedCalibrationTakesTheFramesSize) {
  UAV_DATA_OR_SKIP(left, "kitti_seq00/image_0/000000.png");
  UAV_DATA_OR_SKIP(right, "kitti_seq00/image_1/000000.png");
  const std::string dir = testkit::scratch_dir("kitti_sizeless");
  std::ofstream(dir + "/calib.yaml")
      << "%YAML:1.0\nfx: 718.856\ncx: 607.1928\ncy: 185.2157\nbaseline: 0.5372\n";
  const auto r =
      testkit::run_cli("stereo --calib " + dir + "/calib.yaml --left " + left + " --right " +
                       right + " --out " + dir + "/out --backend fallback");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = testkit::read_json(dir + "/out/result.json");
  EXPECT_EQ(j["image_size"][0], 1241);
  EXPECT_EQ(j["image_size"][1], 376);
}

TEST(Kitti, MonoPointsAgreeWithStereoDepthUpToThePosesScale) {
  UAV_DATA_OR_SKIP(left0, "kitti_seq00/image_0/000000.png");
  UAV_DATA_OR_SKIP(left1, "kitti_seq00/image_0/000001.png");
  UAV_DATA_OR_SKIP(right0, "kitti_seq00/image_1/000000.png");
  UAV_DATA_OR_SKIP(poses, "kitti_seq00/groundtruth/poses_frames0-5.txt");
  const std::string dir = testkit::scratch_dir("kitti_mono");
  std::ofstream(dir + "/poses.txt") << tum_from_kitti(poses, 2);
  std::ofstream(dir + "/intrinsics.yaml")
      << "%YAML:1.0\nfx: 718.856\nfy: 718.856\ncx: 607.1928\ncy: 185.2157\n"
         "image_width: 1241\nimage_height: 376\n";
  const auto r =
      testkit::run_cli("mono --calib " + dir + "/intrinsics.yaml --frames " + left0 + " " + left1 +
                       " --poses " + dir + "/poses.txt --out " + dir + "/out --backend fallback");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat l = read_image_gray(left0);
  StereoObstacleDetector det(testkit::fallback_runtime(), kitti_calibration(l.size()), {});
  const cv::Mat depth = det.detect(l, read_image_gray(right0)).depth;
  // Mono points are in frame 1's camera: move them into frame 0's with the pose of frame 1.
  std::ifstream pin(poses);
  std::string skip;
  std::getline(pin, skip);
  Eigen::Matrix3d rot;
  Eigen::Vector3d tr;
  for (int row = 0; row < 3; ++row) pin >> rot(row, 0) >> rot(row, 1) >> rot(row, 2) >> tr[row];
  std::ifstream csv(dir + "/out/points.csv");
  std::string line;
  std::getline(csv, line);  // header
  std::vector<double> ratio;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string src, u, v, x, y, z;
    std::getline(ss, src, ',');
    std::getline(ss, u, ',');
    std::getline(ss, v, ',');
    std::getline(ss, x, ',');
    std::getline(ss, y, ',');
    std::getline(ss, z, ',');
    const Eigen::Vector3d p = rot * Eigen::Vector3d(std::stod(x), std::stod(y), std::stod(z)) + tr;
    if (p.z() < 1) continue;
    const int iu = int(std::lround(718.856 * p.x() / p.z() + 607.1928));
    const int iv = int(std::lround(718.856 * p.y() / p.z() + 185.2157));
    if (iu < 0 || iv < 0 || iu >= depth.cols || iv >= depth.rows) continue;
    const float d = depth.at<float>(iv, iu);
    if (d > 0) ratio.push_back(p.z() / d);
  }
  ASSERT_GT(ratio.size(), 100u);
  std::sort(ratio.begin(), ratio.end());
  const double q1 = ratio[ratio.size() / 4], med = ratio[ratio.size() / 2],
               q3 = ratio[3 * ratio.size() / 4];
  std::cout << ratio.size() << " points, mono z / stereo z: quartiles " << q1 << " " << med << " "
            << q3 << "\n";
  // The two agree on the scene's structure: the ratio is one scale for all points (half the
  // interquartile range within 8 % of the median; measured 5.6 %: stereo alone is uncertain
  // by z sigma_d / (fx B) = 2 % at 20 m, and forward motion gives the mono pair little
  // parallax near the image centre). That scale is not 1 (measured 1.31): the
  // pose of frame 1 moves 0.86 m, more than these two images' own motion. SOURCE.txt infers
  // the frame identity and notes that its disparity, too, needed a factor of about 1.2 to
  // fit the motion.
  EXPECT_LT(0.5 * (q3 - q1) / med, 0.08);
  EXPECT_GT(med, 0.8);
  EXPECT_LT(med, 1.6);
}

}  // namespace
}  // namespace uav
