// The SAD, SIFT and hybrid stereo matchers on rendered textured and low-texture scenes
// (recall / precision per band), the sparse SIFT disparity, and the --matcher parameter.
#include <gtest/gtest.h>

#include <iostream>

#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

using testkit::BandScore;

// Scores `scenes` random scenes (both bands together) for one matcher, with the 64-disparity
// range these block-matching comparisons were made with (the rig's range, 112 here, widens
// SAD's blind strip at the left border).
BandScore run_scenes(StereoMatcher m, int scenes, bool low_texture, unsigned seed0) {
  StereoParams p;
  p.matcher.kind = m;
  p.matcher.num_disparities = 64;
  StereoObstacleDetector det(testkit::fallback_runtime(),
                             synth::rectified_calibration(testkit::scene_camera()), p);
  BandScore all;
  testkit::for_each_scene(scenes, low_texture, seed0, [&](unsigned, const synth::SynthStereo& st) {
    const StereoResult r = det.detect(st.left.image, st.right.image);
    for (const auto& band : r.bands)
      all.add(testkit::score_band(
          band, testkit::band_truth(st.left, band.max_distance_m, band.min_area_px)));
  });
  return all;
}

TEST(StereoMatchersFallback, HybridNoWorseThanSadOnTexturedScenes) {
  const BandScore sad = run_scenes(StereoMatcher::Sad, 6, false, 500);
  const BandScore hyb = run_scenes(StereoMatcher::Hybrid, 6, false, 500);
  std::cout << "textured sad: " << sad.describe() << "\ntextured hybrid: " << hyb.describe()
            << "\n";
  // Reached here: hybrid 15/15 at precision 15/16, SAD 13/15 at 13/15.
  EXPECT_GE(hyb.recall(), sad.recall() - 0.02);
  EXPECT_GE(hyb.precision(), 0.9);
}

TEST(StereoMatchersFallback, HybridRecoversLowTextureObstacles) {
  const BandScore sad = run_scenes(StereoMatcher::Sad, 16, true, 600);
  const BandScore hyb = run_scenes(StereoMatcher::Hybrid, 16, true, 600);
  std::cout << "low texture sad: " << sad.describe() << "\nlow texture hybrid: " << hyb.describe()
            << "\n";
  EXPECT_GT(hyb.truths, 30);
  // Reached here: recall 35/37 (SAD 5/37), precision 35/38. Other seed sets: bench/README.md
  // "Stereo matchers" (300..399: recall 0.88, precision 0.90).
  EXPECT_GE(hyb.recall(), 0.85);
  EXPECT_GE(hyb.recall(), sad.recall() + 0.5);
  EXPECT_GE(hyb.precision(), 0.85);
}

/// Obstacle pixels of the rendered left view whose disparity is within 1 px of the truth.
int obstacle_pixels_right(const StereoResult& r, const synth::SynthStereo& st) {
  int n = 0;
  for (int y = 0; y < r.disparity16.rows; ++y)
    for (int x = 0; x < r.disparity16.cols; ++x)
      n += st.left.labels.at<int>(y, x) >= 0 &&
           std::abs(r.disparity16.at<short>(y, x) / 16.0f - st.disparity.at<float>(y, x)) <= 1;
  return n;
}

// Low-texture scene 602 at 320x240, and its results under two parameter sets.
struct TwoRuns {
  synth::SynthStereo st;
  StereoResult a, b;
};

TwoRuns low_texture_runs(const StereoParams& pa, const StereoParams& pb) {
  const auto cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  synth::SceneOptions so;
  so.low_texture_fraction = 1.0;
  TwoRuns r{synth::render_stereo(synth::random_scene(602, so), cam), {}, {}};
  StereoObstacleDetector da(testkit::fallback_runtime(), synth::rectified_calibration(cam), pa);
  StereoObstacleDetector db(testkit::fallback_runtime(), synth::rectified_calibration(cam), pb);
  r.a = da.detect(r.st.left.image, r.st.right.image);
  r.b = db.detect(r.st.left.image, r.st.right.image);
  return r;
}

TEST(StereoMatchersFallback, SegmentFillIsOffWithZeroThreshold) {
  StereoParams on;
  on.matcher.kind = StereoMatcher::Hybrid;
  StereoParams off = on;
  off.matcher.hybrid.flat_threshold = 0;
  const TwoRuns runs = low_texture_runs(on, off);
  const synth::SynthStereo& st = runs.st;
  const StereoResult &a = runs.a, &b = runs.b;
  // On the obstacles' pixels the fill gives many more disparities within 1 px of the truth.
  EXPECT_GT(obstacle_pixels_right(a, st), 1.1 * obstacle_pixels_right(b, st));
}

TEST(StereoMatchersFallback, SiftGivesSparseRowConsistentDisparity) {
  const auto cam = synth::SynthCamera::make({640, 480}, 450, 0.12);
  const auto st = synth::render_stereo(synth::random_scene(11), cam);
  StereoParams p;
  p.matcher.kind = StereoMatcher::Sift;
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(cam), p);
  const StereoResult r = det.detect(st.left.image, st.right.image);
  ASSERT_GT(r.sift_points, 50);
  ASSERT_EQ(r.disparity16.type(), CV_16SC1);
  int valid = 0, good = 0;
  for (int y = 0; y < r.disparity16.rows; ++y)
    for (int x = 0; x < r.disparity16.cols; ++x) {
      const short d = r.disparity16.at<short>(y, x);
      if (d < 0) continue;
      ++valid;
      good += std::abs(d / 16.0f - st.disparity.at<float>(y, x)) <= 1.0f;
    }
  const double density = double(valid) / double(r.disparity16.total());
  EXPECT_GT(density, 0.02);
  EXPECT_LT(density, 0.5);  // sparse
  EXPECT_GT(double(good) / valid, 0.75);
}

TEST(StereoMatchersFallback, SgmMatcherIsTheDefaultAndRunsNoSift) {
  EXPECT_EQ(StereoParams{}.matcher.kind, StereoMatcher::Sgm);
  const auto cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  const auto st = synth::render_stereo(synth::random_scene(3), cam);
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(cam), {});
  const StereoResult r = det.detect(st.left.image, st.right.image);
  EXPECT_EQ(r.sift_points, 0);
  EXPECT_EQ(r.timing.sift, 0.0);
}

TEST(StereoMatchersFallback, HybridWithoutSiftStillFillsLowTextureSegments) {
  StereoParams hyb;
  hyb.matcher.kind = StereoMatcher::Hybrid;
  hyb.matcher.hybrid.sift_points = false;
  StereoParams sad;
  sad.matcher.kind = StereoMatcher::Sad;
  const TwoRuns runs = low_texture_runs(sad, hyb);
  const StereoResult &a = runs.a, &b = runs.b;
  EXPECT_EQ(b.sift_points, 0);
  // Against the rendered truth: the segment fill without SIFT gets many more of the
  // low-texture obstacles' pixels right than SAD alone.
  const int sad_right = obstacle_pixels_right(a, runs.st),
            hyb_right = obstacle_pixels_right(b, runs.st);
  std::cout << "obstacle pixels within 1 px: sad " << sad_right << ", hybrid " << hyb_right << "\n";
  EXPECT_GT(hyb_right, 1.25 * sad_right);  // measured 11784 against 8247
}

TEST(StereoMatchersFallback, SiftHoleFillIsOptInAndFillsHoles) {
  StereoParams plain;
  plain.matcher.kind = StereoMatcher::Hybrid;
  StereoParams holes = plain;
  holes.matcher.hybrid.hole_fill = true;
  EXPECT_FALSE(StereoParams{}.matcher.hybrid.hole_fill);
  const TwoRuns runs = low_texture_runs(plain, holes);
  const StereoResult &a = runs.a, &b = runs.b;
  ASSERT_GT(b.sift_points, 0);
  // The pixels the hole fill adds, scored against the rendered truth.
  const synth::SynthStereo& st = runs.st;
  int added = 0, added_right = 0;
  for (int y = 0; y < a.disparity16.rows; ++y)
    for (int x = 0; x < a.disparity16.cols; ++x) {
      if (a.disparity16.at<short>(y, x) >= 0 || b.disparity16.at<short>(y, x) < 0) continue;
      ++added;
      added_right +=
          std::abs(b.disparity16.at<short>(y, x) / 16.0f - st.disparity.at<float>(y, x)) <= 1;
    }
  std::cout << "hole fill: " << added << " pixels added, " << added_right << " within 1 px\n";
  // About half of them are right (1000 of 1961): the fill is opt-in because it also fills
  // occlusion strips with the nearer object's plane.
  EXPECT_GT(added, 200);
  EXPECT_GT(added_right, 0.4 * added);
}

}  // namespace
}  // namespace uav
