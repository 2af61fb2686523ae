// stereo::surface_labels, band_obstacles' merging of fragments that lie on one surface and its
// judgment of surfaces at the band's far edge.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <opencv2/core.hpp>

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

// The obstacles of the 4.5 m band of depth map `z` (fx 600), with or without its surfaces.
std::vector<StereoObstacle> band_4_5m(const cv::Mat& z, bool surfaces) {
  stereo::BandObstacleParams p;
  p.band_m = 4.5;
  p.min_area_px = 100;
  const stereo::Pinhole cam{600, 600, 100, 80};
  cv::Mat band = (z > 0) & (z < p.band_m), kept;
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

// The labelling against a flood fill with the same rule (4-neighbours join when their depths
// differ by at most 4 % of the nearer; labels numbered by first pixel in raster order), on
// noisy depth with holes, ramps, steps and shapes that wrap around others (U shapes, whose
// arms meet rows below their first pixels).
TEST(SurfaceLabels, MatchAFloodFillOnNoisyDepth) {
  cv::RNG rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    cv::Mat z(90, 130, CV_32FC1);
    for (int y = 0; y < z.rows; ++y)
      for (int x = 0; x < z.cols; ++x) {
        const double base = 2.0 + ((x / 17 + y / 13 + trial) % 3) * 0.6 + 0.004 * x;
        const bool u_shape = std::abs(x - 60) < 25 && y > 30 && (std::abs(x - 60) > 15 || y > 70);
        z.at<float>(y, x) = float((u_shape ? 1.2 : base) * (1.0 + rng.gaussian(0.012)));
        if (rng.uniform(0.0, 1.0) < 0.08) z.at<float>(y, x) = 0;
      }
    const cv::Mat got = stereo::surface_labels(z);
    cv::Mat want(z.size(), CV_32SC1, cv::Scalar(0));
    int n = 0;
    auto joins = [](float a, float b) { return std::abs(a - b) <= 0.04 * std::min(a, b); };
    for (int y0 = 0; y0 < z.rows; ++y0)
      for (int x0 = 0; x0 < z.cols; ++x0) {
        if (!(z.at<float>(y0, x0) > 0) || want.at<int>(y0, x0)) continue;
        want.at<int>(y0, x0) = ++n;
        std::deque<cv::Point> todo{{x0, y0}};
        while (!todo.empty()) {
          const cv::Point p = todo.front();
          todo.pop_front();
          const cv::Point next[4] = {
              {p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
          for (const cv::Point& q : next) {
            if (q.x < 0 || q.y < 0 || q.x >= z.cols || q.y >= z.rows) continue;
            const float zq = z.at<float>(q), zp = z.at<float>(p);
            if (!(zq > 0) || want.at<int>(q) || !joins(zp, zq)) continue;
            want.at<int>(q) = n;
            todo.push_back(q);
          }
        }
      }
    ASSERT_GT(n, 20);
    EXPECT_EQ(cv::countNonZero(got != want), 0) << "trial " << trial;
  }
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

// The 4.5 m band's pixel bound holds at its far edge (0.08 m^2 at 4.5 m, fx 600: 1422 px): a
// 60x30 px sliver at 1.5 m passes it (1800 px) but covers 0.011 m^2 there, under the minimum at
// its own depth, and is dropped; a 60x60 px face at 3 m (0.09 m^2) stays. (The fisheye pair's
// extra box in EquidistantPair was such a sliver, of mixed disparities at a soft edge.)
TEST(BandObstacles, PartSmallerThanTheMetricMinimumAtItsDepthIsDropped) {
  cv::Mat z(160, 200, CV_32FC1, cv::Scalar(0));
  z(cv::Rect(10, 20, 60, 30)).setTo(1.5);
  z(cv::Rect(110, 60, 60, 60)).setTo(3.0);
  const stereo::Pinhole cam{600, 600, 100, 80};
  stereo::BandObstacleParams p;
  p.band_m = 4.5;
  p.min_area_px = stereo::min_area_px_at(0.08, cam, p.band_m);
  cv::Mat band = (z > 0) & (z < p.band_m), kept;
  ASSERT_EQ(stereo::band_obstacles(band, z, z, cam, p, kept, cv::Mat()).size(), 2u);
  p.min_area_m2 = 0.08;
  const auto found = stereo::band_obstacles(band, z, z, cam, p, kept, cv::Mat());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].bbox_px, cv::Rect(110, 60, 60, 60));
  EXPECT_EQ(cv::countNonZero(kept(cv::Rect(10, 20, 60, 30))), 0);
}

// The 4.5 m band's obstacles (fx 600, metric minimum 0.08 m^2) of a 160x200 view holding one
// part at 0.7 m: `width` px wide from column 80, `rows` px tall from the top.
std::vector<StereoObstacle> near_pole_obstacles(int width, int rows) {
  const stereo::Pinhole cam{600, 600, 100, 80};
  stereo::BandObstacleParams p;
  p.band_m = 4.5;
  p.min_area_px = stereo::min_area_px_at(0.08, cam, p.band_m);
  p.min_area_m2 = 0.08;
  cv::Mat z(160, 200, CV_32FC1, cv::Scalar(0));
  z(cv::Rect(80, 0, width, rows)).setTo(0.7);
  cv::Mat band = (z > 0) & (z < p.band_m), kept;
  return stereo::band_obstacles(band, z, z, cam, p, kept, cv::Mat());
}

// A pole 30 px wide at 0.7 m from the top of the view to its bottom (fx 600): 4800 px, 0.0065
// m^2 seen, under the metric minimum, but the view cuts it on both sides, so it is larger than
// it shows and stays; the same pole ending 40 px above the bottom is seen whole there and
// dropped as before.
TEST(BandObstacles, PartTheViewCutsOnTwoSidesNeedsOnlyThePixelMinimum) {
  const auto found = near_pole_obstacles(30, 160);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].bbox_px, cv::Rect(80, 0, 30, 160));
  EXPECT_EQ(near_pole_obstacles(30, 120).size(), 0u);
}

// The same exemption needs a width across the cut: a strip 10 px wide (1600 px, over the pixel
// minimum) at 0.7 m from the top of the view to its bottom is 1.2 cm wide (fx 600), under
// min_cut_width_m (3 cm), and is dropped; the 30 px pole above (3.5 cm) passes.
TEST(BandObstacles, PartTheViewCutsNeedsAWidthAcrossTheCut) {
  EXPECT_EQ(near_pole_obstacles(10, 160).size(), 0u);
  EXPECT_EQ(near_pole_obstacles(30, 160).size(), 1u);
}

// A face at 3.5 m, an occluder at 1.8 m beside it and, beyond that, a face at `far` m (fx 600,
// 50 px between the faces: twice the merge gap). At 3.6 m the far face is the same surface
// seen on both sides of the occluder and merges with the near one; at 4.0 m (14 % deeper, within
// the split ratio but not within half of it) it is another obstacle and stays apart.
TEST(BandObstacles, FacesBesideAnOccluderMergeOnlyAtOneDepth) {
  for (const double far : {3.6, 4.0}) {
    const cv::Mat z = columns_depth(20, 150, [&](int x) {
      return x < 60 ? 3.5 : x < 110 ? 1.8 : far;
    });
    const auto found = band_4_5m(z, false);
    ASSERT_EQ(found.size(), far < 3.8 ? 2u : 3u) << far;
    EXPECT_NEAR(found[0].median_distance_m, 1.8, 1e-6) << far;          // the occluder, nearest
    EXPECT_GE(found.back().bbox_px.width, far < 3.8 ? 130 : 1) << far;  // both faces in one
  }
}

// The obstacles of the 4.5 m band when `depth` holds every distance (as in the pipeline:
// obstacle depths of the whole frame), fx 600, with the surfaces, edge rule at `tolerance`.
std::vector<StereoObstacle> band_4_5m_edge(const cv::Mat& z, double tolerance) {
  stereo::BandObstacleParams p;
  p.band_m = 4.5;
  p.min_area_px = 100;
  p.edge_tolerance = tolerance;
  const stereo::Pinhole cam{600, 600, 100, 80};
  cv::Mat band = (z > 0) & (z < p.band_m), kept;
  return stereo::band_obstacles(band, z, z, cam, p, kept, stereo::surface_labels(z));
}

// A 120x120 face whose depth waves around the band's far edge (the matcher's noise over a
// face at 4.4 m: 4.2-4.6 m, a third of it beyond). Judged whole it is one obstacle with all
// its pixels; by the threshold alone the band keeps only the stripes nearer than the edge.
TEST(BandObstacles, FaceReadAroundTheFarEdgeIsKeptWhole) {
  const cv::Mat z =
      columns_depth(40, 160, [](int x) { return 4.4 + 0.2 * std::sin(2 * M_PI * x / 30.0); });
  const auto cut = band_4_5m_edge(z, 0);
  ASSERT_GE(cut.size(), 1u);
  EXPECT_LT(cut[0].area_px, 0.8 * 120 * 120);
  const auto whole = band_4_5m_edge(z, 0.1);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].bbox_px, cv::Rect(40, 20, 120, 120));
  EXPECT_EQ(whole[0].area_px, 120 * 120);
  EXPECT_NEAR(whole[0].median_distance_m, 4.4, 0.05);
}

// The same face at 4.6 m (4.4-4.8 m): the stripes that read nearer than the edge are noise on
// a face beyond the band, and no obstacle of the band.
TEST(BandObstacles, FaceBeyondTheFarEdgeGivesNoObstacle) {
  const cv::Mat z =
      columns_depth(40, 160, [](int x) { return 4.6 + 0.2 * std::sin(2 * M_PI * x / 30.0); });
  EXPECT_GE(band_4_5m_edge(z, 0).size(), 1u);
  EXPECT_EQ(band_4_5m_edge(z, 0.1).size(), 0u);
}

// A face receding from 3.5 to 5.5 m crosses the edge but is not at it: its nearer part is the
// band's obstacle, as by the threshold alone.
TEST(BandObstacles, FaceRecedingThroughTheEdgeKeepsItsNearerPart) {
  const cv::Mat z = columns_depth(40, 160, [](int x) { return 3.5 + 2.0 * (x - 40) / 119.0; });
  const auto cut = band_4_5m_edge(z, 0), judged = band_4_5m_edge(z, 0.1);
  ASSERT_EQ(cut.size(), 1u);
  ASSERT_EQ(judged.size(), 1u);
  EXPECT_EQ(judged[0].bbox_px, cut[0].bbox_px);
  EXPECT_LT(judged[0].bbox_px.x + judged[0].bbox_px.width, 105);
}

}  // namespace
}  // namespace uav
