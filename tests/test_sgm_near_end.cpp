// The SITL wall course (tests/sitl/course_wall.json) seen from 5.2 m: a textured wall
// below a featureless sky. Nothing in the sky may read as an obstacle right in front of the
// drone. With P2 reduced across intensity edges and no floor on P2' (p2_edge 8, floor 0) the
// paths cross the sky's edge for P1 alone, the sky no longer takes the wall's disparity, and
// its noise matches are random lanes; the obstacle fan reports the nearest of them, so it read
// 0.55-0.73 m (the near end of the 48-disparity range) and the closed loop stopped short.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "fly_course.hpp"
#include "support/test_support.hpp"
#include "uav/obstacle_distance.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_fan.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

/// The fan's nearest element (cm) and the pixels within 4 lanes of the range's near end.
struct NearEnd {
  int fan_min_cm = 0;
  int near_end_px = 0;
};

NearEnd wall_course_at(const cli::SimCourse& c, StereoObstacleDetector& det, double distance_m) {
  synth::SynthCamera cam = c.camera;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, -1.0, 8.0 - distance_m);  // 1 m up, wall face at 8 m
  cam.pose = pose;
  synth::RenderOptions ro;
  ro.noise_sigma = c.noise_sigma;
  const synth::SynthStereo st = synth::render_stereo(c.scene, cam, ro);
  const StereoResult r = det.detect(st.left.image, st.right.image);
  // The fan's settings built where the call takes them (a copy of their empty optional ground
  // trips GCC's maybe-uninitialized check in the sanitizer builds).
  auto sitl_fan = [] {
    ObstacleDistanceParams p;
    p.height_band_m = 0.5;  // as tests/sitl/run_sitl.sh
    return p;
  };
  const ObstacleDistance od = obstacle_distance_from_stereo(r, det.rig(), det.params(), sitl_fan());
  NearEnd out;
  out.fan_min_cm = 1 << 16;
  for (int i = 0; i < od.elements_in_view; ++i)
    out.fan_min_cm = std::min<int>(out.fan_min_cm, od.distances_cm[std::size_t(i)]);
  const int near16 = (det.disparity_range().num_disparities - 4) * 16;
  for (int y = 0; y < r.disparity16.rows; ++y)
    for (int x = 0; x < r.disparity16.cols; ++x)
      out.near_end_px += r.disparity16.at<short>(y, x) >= near16;
  return out;
}

TEST(SgmNearEnd, SkyAboveTheWallCourseGivesNoPhantomWithTheDefaults) {
  const cli::SimCourse c =
      cli::read_course(std::string(UAV_SOURCE_DIR) + "/tests/sitl/course_wall.json");
  const StereoParams defaults;
  // The pipeline reduces P2 across edges, with the floor that keeps the sky on its edge.
  EXPECT_GT(defaults.matcher.sgm.p2_edge, 0);
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(c.camera),
                             defaults);
  ASSERT_EQ(det.disparity_range().num_disparities, 48);
  const NearEnd at = wall_course_at(c, det, 5.2);
  EXPECT_GE(at.fan_min_cm, int(0.9 * 520));
  EXPECT_LE(at.near_end_px, 5);
  // Without the floor the same views read a phantom at the range's near end.
  StereoParams no_floor = defaults;
  no_floor.matcher.sgm.p2_edge_floor = 0;
  StereoObstacleDetector bare(testkit::fallback_runtime(), synth::rectified_calibration(c.camera),
                              no_floor);
  const NearEnd n = wall_course_at(c, bare, 5.2);
  EXPECT_LT(n.fan_min_cm, 100);
  EXPECT_GT(n.near_end_px, 40);
}

}  // namespace
}  // namespace uav
