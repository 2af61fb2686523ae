// Middlebury 2001/2003 accuracy: sad_disparity is no worse than cv::StereoBM (same prefilter,
// block size and range) in bad-pixel rate, at equal or higher density.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/middlebury.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/stereo_eval.hpp"

namespace uav {
namespace {

TEST(MiddleburyFallback, NoWorseThanStereoBM) {
  UAV_DATA_OR_SKIP(middlebury, "middlebury");
  const std::string data = std::filesystem::path(middlebury).parent_path().string();
  int scored = 0;
  for (const auto& c : testkit::middlebury_cases()) {
    testkit::MiddleburyPair pair;
    if (!testkit::load_middlebury(data, c, pair)) {
      ADD_FAILURE() << "Middlebury pair " << c.name << " missing under " << data;
      continue;
    }
    SCOPED_TRACE(c.name);
    cv::Mat ours, ref;
    sad_disparity(testkit::fallback_runtime(), pair.left, pair.right, ours,
                  testkit::middlebury_params(c));
    testkit::middlebury_stereobm(c)->compute(pair.left, pair.right, ref);
    const DisparityScore a =
        score_disparity(testkit::disparity_px(ours), pair.gt_px, c.num_disparities);
    const DisparityScore b =
        score_disparity(testkit::disparity_px(ref), pair.gt_px, c.num_disparities);
    EXPECT_GT(a.evaluated, 10000);
    EXPECT_EQ(a.evaluated, b.evaluated);
    EXPECT_LE(a.bad1, b.bad1) << "ours " << a.bad1 << " vs StereoBM " << b.bad1;
    EXPECT_GE(a.density, b.density) << "ours " << a.density << " vs StereoBM " << b.density;
    ++scored;
  }
  EXPECT_EQ(scored, 4);
}

TEST(MiddleburyScore, CountsBadPixelsAndDensity) {
  // 2 x 4 ground truth, one unknown pixel, left border 1: 5 evaluated pixels.
  cv::Mat gt = (cv::Mat_<float>(2, 4) << 5, 5, 5, 0, 5, 5, 5, 5);
  cv::Mat d = (cv::Mat_<float>(2, 4) << 9, 5.5f, 6.5f, 3, 0, 7.5f, std::nanf(""), 4.0f);
  const DisparityScore s = score_disparity(d, gt, 1);
  EXPECT_EQ(s.evaluated, 5);             // (1,0) (2,0) (1,1) (2,1) (3,1)
  EXPECT_DOUBLE_EQ(s.density, 4.0 / 5);  // NaN is invalid
  EXPECT_DOUBLE_EQ(s.bad1, 2.0 / 4);     // 6.5 and 7.5 are > 1 px off
  EXPECT_DOUBLE_EQ(s.bad2, 1.0 / 4);     // 7.5
  EXPECT_THROW(score_disparity(cv::Mat(2, 4, CV_16SC1), gt, 0), Error);
}

}  // namespace
}  // namespace uav
