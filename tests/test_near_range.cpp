// The disparity range follows the rig: with the defaults (--min-range 0.5 m) an obstacle at
// 1.0 m in front of a 640x480, 60 degree, 15 cm rig is measured and found, where a fixed
// 64-disparity range (1.3 m nearest) would leave it unmeasured.
#include <gtest/gtest.h>

#include <cmath>

#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

synth::SynthCamera wide_rig() {
  const double fx = 320.0 / std::tan(30.0 * M_PI / 180.0);  // 60 degrees across 640 px
  return synth::SynthCamera::make({640, 480}, fx, 0.15);
}

/// One textured box whose front face is `z` metres ahead, before a textured wall.
synth::SynthStereo box_at(double z) {
  synth::SynthScene scene;
  scene.seed = 41;
  synth::Obstacle o;
  o.kind = synth::ObstacleKind::Box;
  o.width = 0.8;
  o.height = 1.6;
  o.depth = 0.5;
  o.base = Eigen::Vector3d(0.1, scene.ground_y, z + 0.5 * o.depth);
  o.texture_seed = 7;
  scene.obstacles.push_back(o);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  return synth::render_stereo(scene, wide_rig(), ro);
}

TEST(NearRange, DisparityRangeFollowsTheRig) {
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(wide_rig()),
                             StereoParams{});
  const DisparityRange r = det.disparity_range();
  // fx B = 83.1 px m: 167 disparities reach 0.5 m, rounded up to 176.
  EXPECT_EQ(r.num_disparities, 176);
  EXPECT_LE(r.min_range_m, 0.5);
  StereoParams fixed;
  fixed.matcher.num_disparities = 64;
  EXPECT_NEAR(StereoObstacleDetector(testkit::fallback_runtime(),
                                     synth::rectified_calibration(wide_rig()), fixed)
                  .disparity_range()
                  .min_range_m,
              83.14 / 63, 0.01);
}

TEST(NearRange, ObstacleAtOneMetreIsFoundWithDefaults) {
  const synth::SynthStereo st = box_at(1.0);
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(wide_rig()),
                             StereoParams{});
  const StereoResult r = det.detect(st.left.image, st.right.image);
  ASSERT_FALSE(r.bands.empty());
  const BandResult& near = r.bands.front();  // 2 m
  const auto truth = testkit::band_truth(st.left, near.max_distance_m, near.min_area_px);
  ASSERT_EQ(truth.size(), 1u);
  const testkit::BandScore s = testkit::score_band(near, truth);
  EXPECT_EQ(s.found, 1) << s.describe();
  ASSERT_FALSE(near.obstacles.empty());
  // Its distance is measured, not clipped at the range's end (1.3 m for 64 disparities).
  double best = 1e9;
  for (const auto& o : near.obstacles) best = std::min(best, std::abs(o.median_distance_m - 1.0));
  EXPECT_LT(best, 0.1);
}

}  // namespace
}  // namespace uav
