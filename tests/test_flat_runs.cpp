// Flat masks, flat row runs and the left-right run matching of the hybrid matcher.
#include <gtest/gtest.h>

#include "stereo/flat_runs.hpp"
#include "support/test_support.hpp"

namespace uav::stereo {
namespace {

RunMatchParams range_0_63() {
  RunMatchParams p;
  p.min_disparity = 0;
  p.max_disparity = 63;
  p.focal_px = 300;
  return p;
}

TEST(FlatRunsFallback, RunsAndMeansOfOneRow) {
  cv::Mat flat(1, 12, CV_8UC1, cv::Scalar(0)), grey(1, 12, CV_8UC1, cv::Scalar(50));
  flat.colRange(2, 5).setTo(255);
  flat.colRange(8, 12).setTo(255);
  grey.colRange(8, 12).setTo(90);
  grey.at<uchar>(0, 2) = 53;
  std::vector<FlatRun> runs;
  flat_runs(flat, grey, 0, runs);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].x0, 2);
  EXPECT_EQ(runs[0].x1, 4);
  EXPECT_FLOAT_EQ(runs[0].mean, 51.0f);
  EXPECT_EQ(runs[1].x0, 8);
  EXPECT_EQ(runs[1].x1, 11);
  EXPECT_FLOAT_EQ(runs[1].mean, 90.0f);
}

TEST(FlatRunsFallback, InteriorRunMatchesByBothEnds) {
  RunMatch m;
  // Same shade 20 px to the left, one pixel shorter (slant): both ends measured.
  ASSERT_TRUE(
      match_flat_run({100, 160, 120}, {{10, 30, 60}, {80, 139, 121}}, 320, range_0_63(), m));
  EXPECT_TRUE(m.has_left && m.has_right);
  EXPECT_FLOAT_EQ(m.d_left, 20);
  EXPECT_FLOAT_EQ(m.d_right, 21);
  // Another shade, or a run much shorter than the slant allows, is no match.
  EXPECT_FALSE(match_flat_run({100, 160, 120}, {{80, 140, 130}}, 320, range_0_63(), m));
  EXPECT_FALSE(match_flat_run({100, 160, 120}, {{80, 120, 120}}, 320, range_0_63(), m));
  // Offsets outside the disparity range are no match.
  EXPECT_FALSE(match_flat_run({100, 160, 120}, {{20, 80, 120}}, 320, range_0_63(), m));
}

TEST(FlatRunsFallback, TwoCandidatesAreAmbiguous) {
  RunMatch m;
  EXPECT_FALSE(
      match_flat_run({100, 130, 120}, {{80, 110, 120}, {60, 90, 119}}, 320, range_0_63(), m));
}

TEST(FlatRunsFallback, RunsAtTheBorderMeasureTheirSeenEndOnly) {
  RunMatch m;
  // Left border: the candidate starts at the border too; the right end gives d.
  ASSERT_TRUE(match_flat_run({0, 50, 100}, {{0, 38, 100}}, 320, range_0_63(), m));
  EXPECT_FALSE(m.has_left);
  EXPECT_TRUE(m.has_right);
  EXPECT_FLOAT_EQ(m.d_right, 12);
  EXPECT_FALSE(match_flat_run({0, 50, 100}, {{3, 38, 100}}, 320, range_0_63(), m));
  // Right border: the right view sees at least as much, up to x1 - d.
  ASSERT_TRUE(match_flat_run({250, 319, 100}, {{235, 310, 100}}, 320, range_0_63(), m));
  EXPECT_TRUE(m.has_left);
  EXPECT_FALSE(m.has_right);
  EXPECT_FLOAT_EQ(m.d_left, 15);
  EXPECT_FALSE(match_flat_run({250, 319, 100}, {{235, 290, 100}}, 320, range_0_63(), m));
  // A run across the whole row has no end to measure.
  EXPECT_FALSE(match_flat_run({0, 319, 100}, {{0, 319, 100}}, 320, range_0_63(), m));
}

TEST(FlatRunsFallback, StepCutSeparatesTwoShadesTheFlatnessTestJoins) {
  cv::Mat grey(40, 60, CV_8UC1, cv::Scalar(120));
  grey.colRange(30, 60).setTo(128);
  FlatMaskParams p;
  p.step_threshold = 0;
  const cv::Mat joined = flat_mask(testkit::fallback_runtime(), grey, p);
  EXPECT_EQ(cv::countNonZero(joined.row(20)), 60);
  p.step_threshold = 2;
  const cv::Mat cut = flat_mask(testkit::fallback_runtime(), grey, p);
  EXPECT_EQ(cut.at<uchar>(20, 29), 0);
  EXPECT_EQ(cut.at<uchar>(20, 30), 0);
  EXPECT_EQ(cut.at<uchar>(20, 10), 255);
  EXPECT_EQ(cut.at<uchar>(20, 50), 255);
}

}  // namespace
}  // namespace uav::stereo
