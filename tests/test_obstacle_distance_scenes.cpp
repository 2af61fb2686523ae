// The obstacle fan through the whole stereo pipeline on rendered scenes, against the fan of
// the true geometry (issue: >= 90 % of the sectors in view agree within 10 %, none unknown).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/obstacle_distance.hpp"
#include "uav/sad_disparity.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_fan.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

/// The true fan: the rendered depth of obstacle (and wall) pixels only - the ground is not an
/// obstacle - over the columns the rig measures, nearest point per sector (min_points 1).
ObstacleDistance true_fan(const synth::SynthView& view, cv::Range measured_columns) {
  cv::Mat depth = view.depth.clone();
  depth.setTo(0.0f, view.labels == synth::kLabelGround);
  depth.setTo(0.0f, view.labels == synth::kLabelSky);
  ObstacleDistanceParams p;  // defaults otherwise
  p.view_columns = measured_columns;
  p.min_points = 1;
  const synth::SynthCamera& c = view.camera;
  return obstacle_distance_from_depth(depth, c.fx, c.fy, c.cx, c.cy, p);
}

/// A sector agrees when both read clear (max + 1), or both see an obstacle within 10 % of the
/// true range. Near the fan's far limit a sector may legitimately flip between the two: a true
/// range within 10 % of max_distance counts as either.
bool agrees(std::uint16_t got, std::uint16_t truth, std::uint16_t max_cm) {
  const std::uint16_t clear = max_cm + 1;
  if (truth == clear) return got == clear || got >= 0.9 * max_cm;
  if (got == clear) return truth >= 0.9 * max_cm;
  return std::abs(double(got) - truth) <= 0.1 * truth;
}

TEST(ObstacleDistanceScenes, PipelineFanAgreesWithTheTrueNearestObstacle) {
  Runtime& rt = testkit::fallback_runtime();
  const synth::SynthCamera cam = testkit::scene_camera();
  StereoParams sp;
  StereoObstacleDetector det(rt, synth::rectified_calibration(cam), sp);
  int in_view = 0, agree = 0, obstacle_sectors = 0;
  std::ostringstream misses;
  testkit::for_each_scene(6, false, 300, [&](unsigned seed, const synth::SynthStereo& st) {
    const StereoResult r = det.detect(st.left.image, st.right.image);
    // Default parameters, built in place (copying one trips GCC 12's -Wmaybe-uninitialized
    // on std::optional<GroundPlane> in the -O1 sanitizer build).
    const ObstacleDistance got =
        obstacle_distance_from_stereo(r, det.rig(), det.params(), ObstacleDistanceParams{});
    const ObstacleDistance truth =
        true_fan(st.left, stereo_view_columns(cam.size.width, det.params()));
    ASSERT_EQ(got.elements_in_view, truth.elements_in_view);
    ASSERT_FLOAT_EQ(got.angle_offset_deg, truth.angle_offset_deg);
    ASSERT_FLOAT_EQ(got.increment_deg, truth.increment_deg);
    for (int i = 0; i < ObstacleDistance::kElements; ++i) {
      if (i >= got.elements_in_view) {
        EXPECT_EQ(got.distances_cm[i], ObstacleDistance::kUnknown) << "seed " << seed << " #" << i;
        continue;
      }
      EXPECT_NE(got.distances_cm[i], ObstacleDistance::kUnknown) << "seed " << seed << " #" << i;
      ++in_view;
      if (truth.distances_cm[i] != truth.max_distance_cm + 1) ++obstacle_sectors;
      if (agrees(got.distances_cm[i], truth.distances_cm[i], got.max_distance_cm))
        ++agree;
      else
        misses << " s" << seed << "#" << i << ":" << got.distances_cm[i] << "/"
               << truth.distances_cm[i];
    }
  });
  const double rate = double(agree) / in_view;
  std::cout << "fan sectors in view: " << in_view << " (" << obstacle_sectors
            << " with a true obstacle), agreeing within 10 %: " << agree << " = " << rate
            << "\nmisses (got/true cm):" << misses.str() << "\n";
  EXPECT_GT(obstacle_sectors, in_view / 4);  // the scenes must exercise obstacle sectors
  EXPECT_GE(rate, 0.9) << misses.str();
}

// The early fan (set_depth_ready, what `fly` sends): called once per detect, before the bands
// exist, and the same fan as the finished result gives.
TEST(ObstacleDistanceScenes, FanFromTheDepthReadyCallbackIsTheFinishedResultsFan) {
  Runtime& rt = testkit::fallback_runtime();
  const synth::SynthCamera cam = testkit::scene_camera();
  StereoParams sp;
  StereoObstacleDetector det(rt, synth::rectified_calibration(cam), sp);
  int calls = 0;
  ObstacleDistance early;
  det.set_depth_ready([&](const StereoResult& partial) {
    ++calls;
    EXPECT_TRUE(partial.bands.empty());
    EXPECT_TRUE(partial.points.empty());
    EXPECT_FALSE(partial.depth.empty());
    early =
        obstacle_distance_from_stereo(partial, det.rig(), det.params(), ObstacleDistanceParams{});
  });
  const synth::SynthStereo st = synth::render_stereo(synth::random_scene(11), cam);
  const StereoResult r = det.detect(st.left.image, st.right.image);
  ASSERT_EQ(calls, 1);
  ASSERT_FALSE(r.bands.empty());
  const ObstacleDistance done =
      obstacle_distance_from_stereo(r, det.rig(), det.params(), ObstacleDistanceParams{});
  int known = 0;
  for (int i = 0; i < ObstacleDistance::kElements; ++i) {
    EXPECT_EQ(early.distances_cm[i], done.distances_cm[i]) << "sector " << i;
    known += done.distances_cm[i] < done.max_distance_cm;
  }
  EXPECT_GT(known, 0);  // the scene has obstacles in range: the comparison is not all "far"
  det.set_depth_ready(nullptr);
  det.detect(st.left.image, st.right.image);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace uav
