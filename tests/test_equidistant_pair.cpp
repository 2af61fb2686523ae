// A fisheye (equidistant, Kannala-Brandt k1..k4) stereo pair made from rendered pinhole views
// with known coefficients, read through a Kalibr camchain (pinhole-equi): the detector's
// rectified rows line up within half a pixel, and it finds the obstacles of the pinhole pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/kalibr_camchain.hpp"
#include "support/row_alignment.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

constexpr double kBaseline = 0.12, kFocal = 200;
const cv::Size kSize(320, 240);

// Two textured boxes on textured ground, one in each distance band, a wall behind.
synth::SynthScene two_boxes() {
  synth::SynthScene scene;
  scene.wall_z = 9;
  scene.seed = 11;
  synth::Obstacle near_box;
  near_box.base = Eigen::Vector3d(-0.45, scene.ground_y, 1.7);
  near_box.width = 0.6;
  near_box.height = 1.5;
  near_box.depth = 0.4;
  near_box.texture_seed = 5;
  synth::Obstacle far_box = near_box;
  far_box.id = 1;
  far_box.base = Eigen::Vector3d(0.65, scene.ground_y, 3.4);
  far_box.width = 0.8;
  far_box.height = 1.9;
  far_box.texture_seed = 9;
  scene.obstacles = {near_box, far_box};
  return scene;
}

// The view of an equidistant camera (K, D, kSize) at `pose`, from a pinhole render wide enough
// to hold its whole field of view: each fisheye pixel's ray (cv::fisheye::undistortPoints,
// Newton iterations on theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8)) is looked up in
// the pinhole image (cv::remap, bilinear).
cv::Mat equidistant_view(const synth::SynthScene& scene, const CameraIntrinsics& cam,
                         const Eigen::Isometry3d& pose) {
  synth::SynthCamera wide = synth::SynthCamera::make(cv::Size(560, 420), kFocal, kBaseline);
  const cv::Mat source = synth::render_view(scene, wide, pose).image;
  std::vector<cv::Point2d> distorted, rays;
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) distorted.emplace_back(x, y);
  cv::fisheye::undistortPoints(
      distorted, rays, cv::Mat(cam.K), cam.D, cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 50, 1e-12));
  cv::Mat map_x(kSize, CV_32FC1), map_y(kSize, CV_32FC1);
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) {
      const cv::Point2d& r = rays[std::size_t(y * kSize.width + x)];
      const double sx = wide.fx * r.x + wide.cx, sy = wide.fy * r.y + wide.cy;
      EXPECT_TRUE(sx >= 0 && sy >= 0 && sx <= source.cols - 1 && sy <= source.rows - 1)
          << "fisheye pixel (" << x << ", " << y << ") outside the pinhole render";
      map_x.at<float>(y, x) = float(sx);
      map_y.at<float>(y, x) = float(sy);
    }
  cv::Mat view;
  cv::remap(source, view, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return view;
}

CameraIntrinsics fisheye_camera(double fx, double cx, double cy, std::array<double, 4> k) {
  CameraIntrinsics c;
  c.K = cv::Matx33d(fx, 0, cx, 0, fx * 0.995, cy, 0, 0, 1);
  c.D = (cv::Mat_<double>(1, 4) << k[0], k[1], k[2], k[3]);
  c.model = LensModel::Equidistant;
  c.image_size = kSize;
  return c;
}

// Nearest distances of a band's obstacles, ascending.
std::vector<double> distances(const BandResult& band) {
  std::vector<double> d;
  for (const StereoObstacle& o : band.obstacles) d.push_back(o.min_distance_m);
  std::sort(d.begin(), d.end());
  return d;
}

TEST(EquidistantPair, RectifiedRowsAlignAndObstaclesMatchThePinholePair) {
  const synth::SynthScene scene = two_boxes();
  // The fisheye rig: cam1 0.12 m right of cam0, turned slightly, with its own lens.
  const std::array<CameraIntrinsics, 2> cams{
      fisheye_camera(kFocal, 161.2, 118.4, {0.045, -0.012, 0.003, -0.0006}),
      fisheye_camera(kFocal * 1.01, 158.1, 121.7, {0.038, -0.009, 0.002, -0.0004})};
  Eigen::Isometry3d right_pose = Eigen::Isometry3d::Identity();
  right_pose.linear() = (Eigen::AngleAxisd(0.006, Eigen::Vector3d::UnitX()) *
                         Eigen::AngleAxisd(-0.01, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(0.004, Eigen::Vector3d::UnitZ()))
                            .toRotationMatrix();
  right_pose.translation() = Eigen::Vector3d(kBaseline, 0.002, -0.003);
  const cv::Mat left = equidistant_view(scene, cams[0], Eigen::Isometry3d::Identity());
  const cv::Mat right = equidistant_view(scene, cams[1], right_pose);
  // Kalibr's T_cn_cnm1 takes cam0 coordinates into cam1's: the inverse of cam1's pose.
  const Eigen::Matrix4d T = right_pose.inverse().matrix();
  cv::Matx44d T_cn_cnm1;
  for (int i = 0; i < 16; ++i) T_cn_cnm1(i / 4, i % 4) = T(i / 4, i % 4);
  const std::string chain = testkit::scratch_dir("equidistant_pair") + "/camchain.yaml";
  testkit::write_camchain(chain, cams, "equidistant", T_cn_cnm1);
  const StereoCalibration calib = read_stereo_calibration(chain);
  ASSERT_EQ(calib.left.model, LensModel::Equidistant);

  Runtime& rt = testkit::fallback_runtime();
  StereoObstacleDetector fisheye(rt, calib, StereoParams{});
  const StereoResult f = fisheye.detect(left, right);

  // Rows: left corners found on the same row of the rectified right image.
  const testkit::RowAlignment raw = testkit::row_alignment(left, right, 80);
  const testkit::RowAlignment rect =
      testkit::row_alignment(f.rectified_left, f.rectified_right, 80);
  std::cout << "[          ] median |dy| " << raw.median_abs_dy << " px distorted (" << raw.matches
            << " matches), " << rect.median_abs_dy << " px rectified (" << rect.matches
            << " matches); rectified fx " << fisheye.rig().fx << "\n";
  ASSERT_GE(rect.matches, 30u);
  EXPECT_LT(rect.median_abs_dy, 0.5);
  EXPECT_GT(raw.median_abs_dy, 1.0);

  // Obstacles: those of the pinhole pair of the same scene, at the same distances.
  const synth::SynthCamera pinhole = synth::SynthCamera::make(kSize, kFocal, kBaseline);
  const synth::SynthStereo p = synth::render_stereo(scene, pinhole);
  StereoObstacleDetector reference(rt, synth::rectified_calibration(pinhole), StereoParams{});
  const StereoResult r = reference.detect(p.left.image, p.right.image);
  ASSERT_EQ(f.bands.size(), r.bands.size());
  for (std::size_t b = 0; b < r.bands.size(); ++b) {
    const std::vector<double> df = distances(f.bands[b]), dr = distances(r.bands[b]);
    ASSERT_EQ(df.size(), dr.size()) << "band " << b;
    for (std::size_t i = 0; i < dr.size(); ++i) {
      std::cout << "[          ] band " << b << " obstacle " << i << ": " << df[i] << " m fisheye, "
                << dr[i] << " m pinhole\n";
      EXPECT_NEAR(df[i], dr[i], 0.04 * dr[i]) << "band " << b << " obstacle " << i;
    }
  }
  // Both boxes are found at their true distance in the far band (the near one also in the
  // near band) on the fisheye pair.
  ASSERT_EQ(f.bands.size(), 2u);
  for (const synth::ObstacleTruth& t : p.obstacles) {
    ASSERT_TRUE(t.visible()) << "box " << t.id;
    for (std::size_t b = 0; b < 2; ++b) {
      if (!t.within(f.bands[b].max_distance_m)) continue;
      const std::vector<double> d = distances(f.bands[b]);
      EXPECT_TRUE(
          std::any_of(d.begin(), d.end(),
                      [&](double z) { return std::abs(z - t.min_depth) < 0.05 * t.min_depth; }))
          << "box " << t.id << " at " << t.min_depth << " m not found in band " << b;
    }
  }
}

}  // namespace
}  // namespace uav
