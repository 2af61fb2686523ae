// stereo::surface_labels, band_obstacles' merging of fragments that lie on one surface and its
// mask reaching past the band's edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stereo/band_obstacles.hpp"

namespace uav {
namespace {

// A 200x160 depth map, 0 outside columns [x0, x1): depth(x) from f.
template <typename F>
cv::Mat columns_depth(int x0, int x1, F f) {
  cv::Mat z(160, 200, CV_32FC1, cv::Scalar(0));
  for (int y = 20; y < 140; ++y)
    for (int x = x0; x < x1; ++x) z.at<float>(y, x) = float(f(x));
  return z;
}

// The obstacles of the 4.5 m band of depth map `z` (fx 600), with or without its surfaces;
// the band mask reaches `reach_m` (0: the band's edge).
std::vector<StereoObstacle> band_4_5m(const cv::Mat& z, bool surfaces, double reach_m = 0) {
  stereo::BandObstacleParams p;
  p.band_m = 4.5;
  p.reach_m = reach_m;
  p.min_area_px = 100;
  const stereo::Pinhole cam{600, 600, 100, 80};
  cv::Mat band = (z > 0) & (z < std::max(p.band_m, reach_m)), kept;
  cv::Mat in_band = z.clone();
  in_band.setTo(0, ~band);
  return stereo::band_obstacles(band, in_band, z, cam, p, kept,
                                surfaces ? stereo::surface_labels(z) : cv::Mat());
}

TEST(SurfaceLabels, RampIsOneSurfaceAndAJumpSplitsIt) {
  const cv::Mat ramp = columns_depth(20, 180, [](int x) { return 2.0 + 0.01 * x; });
  cv::Mat l = stereo::surface_labels(ramp);
  EXPECT_EQ(l.at<int>(80, 20), l.at<int>(80, 179));
  EXPECT_GT(l.at<int>(80, 20), 0);
  EXPECT_EQ(l.at<int>(10, 100), 0);  // no depth: no surface
  const cv::Mat step = columns_depth(20, 180, [](int x) { return x < 100 ? 2.0 : 2.5; });
  l = stereo::surface_labels(step);
  EXPECT_NE(l.at<int>(80, 99), l.at<int>(80, 100));
  EXPECT_GT(l.at<int>(80, 99), 0);
  EXPECT_GT(l.at<int>(80, 100), 0);
}

// A face whose middle lies beyond the band (a corner pointing away, 4.2 m at its ends, 4.8 m
// in the middle): the band sees two blobs 60 px apart with the farther middle between them.
// Without the surfaces they stay two obstacles (the gap is three merge gaps and shows
// something farther, not an occluder); on one surface they are one obstacle.
TEST(BandObstacles, FragmentsOfOneSurfaceCutByTheBandMerge) {
  const cv::Mat z =
      columns_depth(40, 160, [](int x) { return 4.8 - 0.6 * std::abs(x - 100) / 60.0; });
  ASSERT_EQ(band_4_5m(z, false).size(), 2u);
  const auto joined = band_4_5m(z, true);
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_LE(joined[0].bbox_px.x, 41);
  EXPECT_GE(joined[0].bbox_px.x + joined[0].bbox_px.width, 159);
}

// Two faces at the same depth but on different surfaces (a gap showing the far wall between
// them) stay apart even with the surfaces given.
TEST(BandObstacles, SameDepthOnTwoSurfacesStaysApart) {
  const cv::Mat z = columns_depth(40, 160, [](int x) { return x < 70 || x >= 130 ? 4.3 : 9.0; });
  EXPECT_EQ(band_4_5m(z, true).size(), 2u);
}

// A frame at 4.4 m whose top bar reads 4.6 m (matching noise at the band's edge: at 3 px of
// disparity, 0.15 px). Cut at the edge, its posts are two obstacles 100 px apart; with the
// mask reaching past the edge the bar joins them into one frame, reported at the posts' depth.
TEST(BandObstacles, NoiseAtTheBandsEdgeDoesNotCutAnObstacle) {
  cv::Mat z(160, 200, CV_32FC1, cv::Scalar(0));
  z(cv::Rect(40, 30, 120, 12)).setTo(4.6);
  z(cv::Rect(40, 42, 20, 100)).setTo(4.4);
  z(cv::Rect(140, 42, 20, 100)).setTo(4.4);
  ASSERT_EQ(band_4_5m(z, true).size(), 2u);
  const auto frame = band_4_5m(z, true, 4.8);
  ASSERT_EQ(frame.size(), 1u);
  EXPECT_EQ(frame[0].bbox_px, cv::Rect(40, 30, 120, 112));
  EXPECT_NEAR(frame[0].median_distance_m, 4.4, 1e-4);
}

// A face at 4.8 m, past the band, whose left quarter reads 4.45 m: cut at the edge, that
// fringe is an obstacle of its own; with the mask reaching past the edge it is seen as part of
// a face whose median lies past the band, and dropped.
TEST(BandObstacles, NearFringeOfAFaceBeyondTheBandIsDropped) {
  const cv::Mat z = columns_depth(40, 160, [](int x) { return x < 70 ? 4.45 : 4.8; });
  ASSERT_EQ(band_4_5m(z, true).size(), 1u);
  EXPECT_TRUE(band_4_5m(z, true, 4.9).empty());
}

}  // namespace
}  // namespace uav
