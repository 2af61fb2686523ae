// snap_fattened_edges: the background strip that a straddling window gave the foreground's
// disparity gets the background's back; the foreground and a flat surface keep theirs.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "stereo/edge_snap.hpp"

namespace uav::stereo {
namespace {

constexpr int kW = 120, kH = 40, kBack = 3, kFront = 9, kBox0 = 60, kBox1 = 90;

// Random texture, one value per pixel (a fixed seed).
cv::Mat texture(unsigned seed) {
  cv::Mat t(kH, kW + 20, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 20, 235);
  return t;
}

// A rectified pair: a background plane at kBack px, a box over columns [kBox0, kBox1) of the
// left view at kFront px, each with its own texture.
void pair(cv::Mat& left, cv::Mat& right) {
  const cv::Mat back = texture(1), front = texture(2);
  left.create(kH, kW, CV_8UC1);
  right.create(kH, kW, CV_8UC1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      left.at<uchar>(y, x) = x >= kBox0 && x < kBox1 ? front.at<uchar>(y, x) : back.at<uchar>(y, x);
      // Right pixel xr shows the box where xr + kFront is on it, else the background at xr + kBack.
      const int xf = x + kFront, xb = x + kBack;
      right.at<uchar>(y, x) = xf >= kBox0 && xf < kBox1 ? front.at<uchar>(y, xf)
                                                        : back.at<uchar>(y, std::min(xb, kW + 19));
    }
}

TEST(EdgeSnap, FattenedStripRightOfTheBoxGetsTheBackgroundBack) {
  cv::Mat left, right;
  pair(left, right);
  // The true disparity, with the 4 columns right of the box fattened to the box's.
  cv::Mat d(kH, kW, CV_16SC1, cv::Scalar(kBack * 16));
  d(cv::Rect(kBox0, 0, kBox1 - kBox0 + 4, kH)).setTo(kFront * 16);
  EdgeSnapParams p;
  EXPECT_GT(snap_fattened_edges(d, left, right, p), 0);
  for (int y = 0; y < kH; ++y) {
    for (int x = kBox1; x < kBox1 + 4; ++x) EXPECT_EQ(d.at<short>(y, x), kBack * 16) << x;
    for (int x = kBox0; x < kBox1; ++x) ASSERT_EQ(d.at<short>(y, x), kFront * 16) << x;
  }
}

TEST(EdgeSnap, FlatImageAndTrueEdgesAreLeftAlone) {
  cv::Mat left, right;
  pair(left, right);
  cv::Mat d(kH, kW, CV_16SC1, cv::Scalar(kBack * 16));
  d(cv::Rect(kBox0, 0, kBox1 - kBox0, kH)).setTo(kFront * 16);
  const cv::Mat truth = d.clone();
  EdgeSnapParams p;
  snap_fattened_edges(d, left, right, p);
  // Left of the box the background is hidden in the right view: no strip test can win there,
  // and right of it the true edge has nothing to give back.
  EXPECT_EQ(cv::countNonZero(d != truth), 0);
  // A featureless pair: no pixel's cost is above the noise floor, nothing changes.
  const cv::Mat flat(kH, kW, CV_8UC1, cv::Scalar(128));
  cv::Mat fat(kH, kW, CV_16SC1, cv::Scalar(kBack * 16));
  fat(cv::Rect(kBox0, 0, 34, kH)).setTo(kFront * 16);
  const cv::Mat before = fat.clone();
  EXPECT_EQ(snap_fattened_edges(fat, flat, flat, p), 0);
  EXPECT_EQ(cv::countNonZero(fat != before), 0);
}

}  // namespace
}  // namespace uav::stereo
