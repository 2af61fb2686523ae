// The detector's disparity clean-up before the bands: mixed pixels at depth edges
// (stereo::invalidate_mixed_pixels) and planar surfaces refit (stereo::refit_surface_planes).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/mixed_pixels.hpp"
#include "stereo/surface_planes.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

constexpr short kInvalid = -16;

// A 120x60 x16 disparity whose row profile is d(x) (pixels).
template <typename F>
cv::Mat rows_of(F d) {
  cv::Mat m(60, 120, CV_16SC1);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<short>(y, x) = short(std::lround(16 * d(x, y)));
  return m;
}

// The mixed pixels of d with the detector's SGM reach (census 9x7: 5 across, 4 down).
cv::Mat mixed_of(const cv::Mat& d, double ratio = 0.1) {
  return stereo::mixed_pixel_mask(d, ratio, 5, 4, kInvalid);
}

TEST(MixedPixels, StripBetweenANearAndAFarSurfaceIsMixed) {
  // A post (10 px) left of x = 50, a 3 px strip at 8 px, the background (1 px) from x = 53.
  const cv::Mat d = rows_of([](int x, int) { return x < 50 ? 10.0 : x < 53 ? 8.0 : 1.0; });
  const cv::Mat m = mixed_of(d);
  EXPECT_EQ(cv::countNonZero(m), 3 * d.rows);
  for (int x = 50; x < 53; ++x) EXPECT_EQ(m.at<uchar>(30, x), 255) << x;
  EXPECT_EQ(m.at<uchar>(30, 49), 0);  // the post's own edge is not
  EXPECT_EQ(m.at<uchar>(30, 53), 0);  // nor the background's
}

TEST(MixedPixels, StripWiderThanTheReachIsNot) {
  // A surface 8 px wide between the two: a real object, not a window's strip.
  const cv::Mat d = rows_of([](int x, int) { return x < 50 ? 10.0 : x < 58 ? 8.0 : 1.0; });
  EXPECT_EQ(cv::countNonZero(mixed_of(d)), 0);
}

TEST(MixedPixels, RecedingSurfacesAndOneSidedStepsAreNot) {
  // Ground-like: disparity growing 2 % a row; a plain step edge; a thin near pole.
  EXPECT_EQ(cv::countNonZero(mixed_of(rows_of([](int, int y) { return 2.0 * std::pow(1.02, y); }))),
            0);
  EXPECT_EQ(cv::countNonZero(mixed_of(rows_of([](int x, int) { return x < 50 ? 10.0 : 1.0; }))), 0);
  EXPECT_EQ(cv::countNonZero(
                mixed_of(rows_of([](int x, int) { return x >= 50 && x < 53 ? 12.0 : 3.0; }))),
            0);
  const cv::Mat strip = rows_of([](int x, int) { return x < 50 ? 10.0 : x < 53 ? 8.0 : 1.0; });
  EXPECT_EQ(cv::countNonZero(mixed_of(strip, 0)), 0);  // ratio 0: off
}

TEST(MixedPixels, HorizontalStripUnderABeamIsMixed) {
  const cv::Mat m = mixed_of(rows_of([](int, int y) { return y < 20 ? 9.0 : y < 22 ? 6.0 : 2.0; }));
  EXPECT_EQ(m.at<uchar>(20, 60), 255);
  EXPECT_EQ(m.at<uchar>(21, 60), 255);
  EXPECT_EQ(m.at<uchar>(19, 60), 0);
  EXPECT_EQ(m.at<uchar>(22, 60), 0);
}

// Gaussian disparity noise of sigma px, smooth over 9x9 pixels as a matcher's window makes
// it (white noise box-filtered and scaled back to sigma).
cv::Mat smooth_noise(cv::Size size, double sigma, unsigned seed) {
  cv::Mat white(size, CV_64FC1), smooth;
  cv::theRNG().state = seed;
  cv::randn(white, 0, sigma * 9);
  cv::blur(white, smooth, {9, 9}, {-1, -1}, cv::BORDER_REFLECT);
  return smooth;
}

// Depth of a 160x120 view: a fronto-parallel face at z (disparity fb / z) inside `box` with
// smooth noise of sigma px; 0 elsewhere.
cv::Mat noisy_face(double fb, double z, double sigma, cv::Rect box, unsigned seed) {
  const cv::Mat noise = smooth_noise({160, 120}, sigma, seed);
  cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(0));
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x)
      depth.at<float>(y, x) = float(fb / (fb / z + noise.at<double>(y, x)));
  return depth;
}

TEST(SurfacePlanes, FarNoisyFaceTakesItsPlanesDepth) {
  const double fb = 13.44;  // 224 px x 6 cm: 3 px of disparity at 4.48 m
  cv::Mat depth = noisy_face(fb, 4.6, 0.3, {40, 32, 60, 48}, 7);
  const cv::Mat before = depth.clone();
  int near_band = 0;
  for (int y = 32; y < 80; ++y)
    for (int x = 40; x < 100; ++x) near_band += before.at<float>(y, x) < 4.5f;
  ASSERT_GT(near_band, 500);  // the noise alone puts a third of the face inside 4.5 m
  stereo::SurfacePlaneParams p;
  p.focal_baseline = fb;
  p.sigma_px = 0.4;
  EXPECT_EQ(stereo::refit_surface_planes(depth, stereo::plane_segments(depth, fb, 0.25), p), 1);
  int inside = 0, replaced = 0;
  for (int y = 32; y < 80; ++y)
    for (int x = 40; x < 100; ++x) {
      const float z = depth.at<float>(y, x);
      inside += z < 4.5f;
      replaced += z != before.at<float>(y, x);
      if (z != before.at<float>(y, x)) {
        EXPECT_NEAR(z, 4.6, 0.25);  // 5 %, against 13 % a pixel: the noise leaves a tilt
      }
    }
  EXPECT_GT(replaced, 2600);  // most of the 2880 pixels
  EXPECT_LT(inside, 60);      // the band edge no longer cuts the face into patches
}

TEST(SurfacePlanes, NearAndCurvedSurfacesKeepTheirDepths) {
  const double fb = 13.44;
  stereo::SurfacePlaneParams p;
  p.focal_baseline = fb;
  p.sigma_px = 0.4;
  // Near (13 px): each pixel is precise already.
  cv::Mat near = noisy_face(fb, 1.0, 0.3, {40, 30, 60, 50}, 8);
  const cv::Mat near_before = near.clone();
  stereo::refit_surface_planes(near, stereo::plane_segments(near, fb, 0.25), p);
  EXPECT_EQ(cv::norm(near, near_before, cv::NORM_INF), 0);
  // A cylinder 2.5-3.7 m away, axis vertical: 2 px of curvature, no plane explains it.
  cv::Mat cyl(120, 160, CV_32FC1, cv::Scalar(0));
  for (int y = 20; y < 100; ++y)
    for (int x = 30; x < 130; ++x) {
      const double u = (x - 80) / 50.0;  // -1..1 across the visible half
      cyl.at<float>(y, x) = float(4.0 - 1.5 * std::sqrt(1 - 0.95 * u * u));
    }
  const cv::Mat cyl_before = cyl.clone();
  EXPECT_EQ(stereo::refit_surface_planes(cyl, stereo::plane_segments(cyl, fb, 0.25), p), 0);
  EXPECT_EQ(cv::norm(cyl, cyl_before, cv::NORM_INF), 0);
}

// The detector on the disparity of a noisy face 4.6 m away (just past the 4.5 m band) on a
// 320x240, 224 px, 6 cm rig: with the planes refit the band stays empty.
std::size_t far_band_obstacles(bool refit) {
  const StereoCalibration calib =
      synth::rectified_calibration(synth::SynthCamera::make({320, 240}, 224, 0.06));
  StereoParams p;
  p.bands.refit_planes = refit;
  p.ground.remove = false;
  StereoObstacleDetector det(testkit::fallback_runtime(), calib, p);
  const double fb = 224 * 0.06;
  const cv::Mat noise = smooth_noise({320, 240}, 0.3, 11);
  cv::Mat d16(240, 320, CV_16SC1, cv::Scalar(16));  // background 13 m
  for (int y = 40; y < 200; ++y)
    for (int x = 60; x < 260; ++x)
      d16.at<short>(y, x) = short(std::lround(16 * (fb / 4.6 + noise.at<double>(y, x))));
  const StereoResult r = det.detect_from_disparity(d16, cv::Mat());
  return r.bands.back().obstacles.size();
}

TEST(StereoDetectorCleanup, FaceJustPastTheBandLeavesItEmpty) {
  EXPECT_GT(far_band_obstacles(false), 0u);  // without the refit the noise makes obstacles
  EXPECT_EQ(far_band_obstacles(true), 0u);
}

TEST(StereoDetectorCleanup, NegativeRatioIsRefused) {
  const StereoCalibration calib =
      synth::rectified_calibration(synth::SynthCamera::make({320, 240}, 224, 0.06));
  StereoParams p;
  p.bands.mixed_pixel_ratio = -0.1;
  EXPECT_THROW(StereoObstacleDetector(testkit::fallback_runtime(), calib, p), Error);
}

}  // namespace
}  // namespace uav
