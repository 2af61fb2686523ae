// remove_speckles: small disparity patches go, large ones and smooth slopes stay.
#include <gtest/gtest.h>

#include "stereo/speckles.hpp"

namespace uav::stereo {
namespace {

constexpr short kInvalid = -16;

TEST(StereoSpeckles, SmallPatchGoesLargeRegionStays) {
  cv::Mat d(60, 80, CV_16SC1, cv::Scalar(kInvalid));
  d(cv::Rect(0, 0, 40, 60)).setTo(20 * 16);  // 2400 px region
  d(cv::Rect(60, 10, 4, 4)).setTo(45 * 16);  // 16 px island
  d(cv::Rect(60, 40, 6, 6)).setTo(30 * 16);  // 36 px island
  d.at<short>(5, 5) = 50 * 16;               // 1 px spike inside the region: its own patch
  remove_speckles(d, 20, kInvalid);
  EXPECT_EQ(d.at<short>(10, 10), 20 * 16);
  EXPECT_EQ(d.at<short>(11, 61), kInvalid);
  EXPECT_EQ(d.at<short>(42, 62), 30 * 16);
  EXPECT_EQ(d.at<short>(5, 5), kInvalid);
}

TEST(StereoSpeckles, SlopeOfOnePixelPerColumnIsOneRegion) {
  cv::Mat d(10, 40, CV_16SC1);
  for (int x = 0; x < 40; ++x) d.col(x).setTo(16 * x);
  const cv::Mat before = d.clone();
  remove_speckles(d, 300, kInvalid);  // 400 px, neighbours within 1 px
  EXPECT_EQ(cv::countNonZero(d != before), 0);
}

TEST(StereoSpeckles, InvalidValuesBelowTheMarkerStayInvalidAndZeroIsOff) {
  cv::Mat d(10, 10, CV_16SC1, cv::Scalar(-100));
  d(cv::Rect(0, 0, 3, 3)).setTo(64);
  cv::Mat off = d.clone();
  remove_speckles(off, 0, kInvalid);
  EXPECT_EQ(cv::countNonZero(off != d), 0);
  remove_speckles(d, 20, kInvalid);
  EXPECT_EQ(cv::countNonZero(d != kInvalid), 0);
  EXPECT_EQ(auto_speckle_px({640, 480}), 38);
  EXPECT_EQ(auto_speckle_px({320, 240}), 20);
}

}  // namespace
}  // namespace uav::stereo
