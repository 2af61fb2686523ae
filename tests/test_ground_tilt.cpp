// The ground under a camera pitched down far (issue 18): found by the search (up to 60 degrees
// from the camera's -y) and, with the pose, around the up it gives; result.json says which.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_output.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

constexpr double kDeg = M_PI / 180;

/// A camera 1.2 m above textured ground, pitched `pitch_deg` down, a box 2.5 m ahead on the
/// ground (its lower 0.5 m in view at 45 degrees); the world's up in the camera frame.
struct PitchedPair {
  synth::SynthStereo stereo;
  synth::SynthCamera camera;
  cv::Vec3d up_camera;
};

PitchedPair pitched_pair(double pitch_deg) {
  synth::SynthScene scene;  // synth world: y down, ground at y = ground_y
  scene.wall_z = std::numeric_limits<double>::infinity();
  synth::Obstacle box;
  box.base = Eigen::Vector3d(0.3, scene.ground_y, 2.5);
  box.width = box.depth = 0.6;
  box.height = 1.0;
  scene.obstacles.push_back(box);
  PitchedPair p;
  p.camera = synth::SynthCamera::make(cv::Size(320, 240), 225, 0.12);
  // Nose down: the optical axis turns from +z towards +y (down).
  p.camera.pose.linear() =
      Eigen::AngleAxisd(-pitch_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.stereo = synth::render_stereo(scene, p.camera);
  const Eigen::Vector3d up = p.camera.pose.linear().transpose() * Eigen::Vector3d(0, -1, 0);
  p.up_camera = cv::Vec3d(up.x(), up.y(), up.z());
  return p;
}

double tilt_deg(const GroundPlane& g) {
  return std::acos(-g.normal[1] / cv::norm(g.normal)) / kDeg;
}

TEST(GroundTilt, CameraPitchedDown45DegreesKeepsItsGround) {
  const PitchedPair p = pitched_pair(45);
  StereoParams sp;
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(p.camera),
                             sp);
  // Without a pose: the search (the old 35-degree limit rejected this ground).
  const StereoResult searched = det.detect(p.stereo.left.image, p.stereo.right.image);
  ASSERT_TRUE(searched.ground) << "no ground plane without a pose";
  EXPECT_EQ(searched.ground_source, "search");
  EXPECT_NEAR(tilt_deg(*searched.ground), 45, 3);
  EXPECT_NEAR(searched.ground->d, 1.2, 0.1);
  // With the pose's up: the same plane, found around it.
  det.set_expected_up(p.up_camera);
  const StereoResult posed = det.detect(p.stereo.left.image, p.stereo.right.image);
  ASSERT_TRUE(posed.ground) << "no ground plane with the pose";
  EXPECT_EQ(posed.ground_source, "pose");
  EXPECT_NEAR(tilt_deg(*posed.ground), 45, 3);
  EXPECT_NEAR(posed.ground->d, 1.2, 0.1);
  const auto j = nlohmann::json::parse(stereo_result_json(posed, det.params(), -1));
  EXPECT_EQ(j["ground_plane"]["source"], "pose");
  EXPECT_NEAR(j["ground_plane"]["tilt_deg"].get<double>(), 45, 3);
  EXPECT_EQ(j["ground_source"], "pose");
  // The box stays an obstacle: most of its pixels are not ground.
  int box_px = 0, box_ground = 0;
  for (int v = 0; v < posed.ground_mask.rows; ++v)
    for (int u = 0; u < posed.ground_mask.cols; ++u)
      if (p.stereo.left.labels.at<int>(v, u) == 0 && posed.depth.at<float>(v, u) > 0) {
        ++box_px;
        box_ground += posed.ground_mask.at<uchar>(v, u) != 0;
      }
  ASSERT_GT(box_px, 100);
  EXPECT_LT(box_ground, box_px / 2);
  // A pose that says the camera is level rules the 45-degree plane out.
  det.set_expected_up(cv::Vec3d(0, -1, 0));
  const StereoResult wrong = det.detect(p.stereo.left.image, p.stereo.right.image);
  if (wrong.ground) {
    EXPECT_LT(tilt_deg(*wrong.ground), StereoObstacleDetector::kPoseGroundToleranceDeg + 1e-6);
  }
}

}  // namespace
}  // namespace uav
