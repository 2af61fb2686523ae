// stereo::distance_to_zero against cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE): the
// same float distances, bit for bit, on random, sparse, blob and outline masks of awkward sizes.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "stereo/distance_transform.hpp"

namespace uav {
namespace {

TEST(DistanceToZero, MatchesOpenCvExactly) {
  cv::RNG rng(77);
  const cv::Size sizes[] = {{1, 1}, {1, 9}, {9, 1}, {7, 5}, {33, 17}, {162, 122}, {97, 201}};
  int cases = 0;
  for (const cv::Size& size : sizes)
    for (int kind = 0; kind < 4; ++kind) {
      cv::Mat m(size, CV_8UC1, cv::Scalar(255));
      if (kind == 0) {
        cv::Mat r(size, CV_8UC1);
        cv::randu(r, 0, 100);
        m.setTo(0, r < 50);
      } else if (kind == 1) {
        cv::Mat r(size, CV_8UC1);
        cv::randu(r, 0, 1000);
        m.setTo(0, r < 3);
      } else {
        for (int i = 0; i < 6; ++i)
          cv::circle(m, {rng.uniform(0, size.width), rng.uniform(0, size.height)},
                     rng.uniform(1, 40), 0, kind == 2 ? cv::FILLED : 1);
      }
      m.at<uchar>(rng.uniform(0, size.height), rng.uniform(0, size.width)) = 0;  // one zero
      cv::Mat ours, theirs;
      stereo::distance_to_zero(m, ours);
      cv::distanceTransform(m, theirs, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      ASSERT_EQ(ours.type(), CV_32FC1);
      ASSERT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0)
          << size << " kind " << kind << ": largest difference";
      ++cases;
    }
  EXPECT_EQ(cases, 28);
}

TEST(DistanceToZero, KnownDistances) {
  cv::Mat m(5, 7, CV_8UC1, cv::Scalar(255));
  m.at<uchar>(0, 0) = 0;
  cv::Mat d;
  stereo::distance_to_zero(m, d);
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(d.at<float>(0, 6), 6.0f);
  EXPECT_FLOAT_EQ(d.at<float>(4, 6), std::sqrt(52.0f));
  EXPECT_FLOAT_EQ(d.at<float>(3, 4), 5.0f);
}

}  // namespace
}  // namespace uav
