// box_filter: OpenCL vs fallback parity, hand-computed cases, OpenCV reference, bad input.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/box_filter.hpp"
#include "uav/error.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::random_image;

const int kSizes[] = {1, 3, 5, 9, 15, 31};

cv::Mat run(Runtime& rt, const cv::Mat& src, int k) {
  cv::Mat dst;
  box_filter(rt, src, dst, BoxFilterParams{k});
  return dst;
}

TEST(BoxFilterOpenCL, ParityU8Exact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes())
    for (int k : kSizes) {
      SCOPED_TRACE(s.name() + " k=" + std::to_string(k));
      cv::Mat src = random_image(s, CV_8UC1, 7 + k);
      EXPECT_EQ(testkit::exact_mismatch(run(*cl, src, k), run(fallback_runtime(), src, k)), "");
    }
  EXPECT_GT(cl->stats().opencl_ops, 0u);
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(BoxFilterOpenCL, ParityF32) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes())
    for (int k : kSizes) {
      SCOPED_TRACE(s.name() + " k=" + std::to_string(k));
      cv::Mat src = random_image(s, CV_32FC1, 11 + k, -5, 20);
      // Same order of additions on both backends: in practice bit-exact; allow float class.
      EXPECT_EQ(testkit::float_mismatch(run(*cl, src, k), run(fallback_runtime(), src, k), 1e-5,
                                        1e-5 * 25),
                "");
    }
}

TEST(BoxFilterFallback, HandComputedDeltaConstantRamp) {
  Runtime& rt = fallback_runtime();
  // Delta: a 1 at (10, 8) spreads into a k x k square of 1/k^2.
  cv::Mat delta = cv::Mat::zeros(17, 21, CV_32FC1);
  delta.at<float>(8, 10) = 1.0f;
  cv::Mat d = run(rt, delta, 5);
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const bool inside = std::abs(x - 10) <= 2 && std::abs(y - 8) <= 2;
      ASSERT_FLOAT_EQ(d.at<float>(y, x), inside ? 1.0f / 25.0f : 0.0f) << x << "," << y;
    }
  // Constant stays constant, borders included (replicate).
  cv::Mat c(9, 13, CV_8UC1, cv::Scalar(77));
  EXPECT_EQ(testkit::exact_mismatch(run(rt, c, 7), c), "");
  // Ramp v = x: interior keeps v; at x = 0 with r = 1 the window is {0, 0, 1} -> 1/3.
  cv::Mat ramp(5, 10, CV_32FC1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 10; ++x) ramp.at<float>(y, x) = float(x);
  cv::Mat r = run(rt, ramp, 3);
  EXPECT_NEAR(r.at<float>(2, 0), 1.0f / 3.0f, 1e-6);
  EXPECT_NEAR(r.at<float>(2, 5), 5.0f, 1e-5);
  EXPECT_NEAR(r.at<float>(0, 9), (8.0f + 9.0f + 9.0f) / 3.0f, 1e-5);
  // u8 rounding: window sum 4 over 9 pixels -> 0.444 -> 0; sum 5 -> 0.556 -> 1.
  cv::Mat u = cv::Mat::zeros(3, 3, CV_8UC1);
  u.at<uchar>(1, 1) = 4;
  EXPECT_EQ(run(rt, u, 3).at<uchar>(1, 1), 0);
  u.at<uchar>(1, 1) = 5;
  EXPECT_EQ(run(rt, u, 3).at<uchar>(1, 1), 1);
}

void expect_matches_opencv(Runtime& rt) {
  for (const auto& s : parity_sizes())
    for (int k : kSizes) {
      SCOPED_TRACE(s.name() + " k=" + std::to_string(k));
      cv::Mat u8 = random_image(s, CV_8UC1, 3 + k), ref;
      cv::boxFilter(u8, ref, -1, cv::Size(k, k), cv::Point(-1, -1), true,
                    cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
      EXPECT_LE(testkit::max_abs_diff(run(rt, u8, k), ref), 1.0);
      cv::Mat f = random_image(s, CV_32FC1, 5 + k, 0, 10);
      cv::boxFilter(f, ref, -1, cv::Size(k, k), cv::Point(-1, -1), true,
                    cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
      EXPECT_EQ(testkit::float_mismatch(run(rt, f, k), ref, 1e-5, 1e-5 * 10), "");
    }
}

TEST(BoxFilterFallback, MatchesOpenCV) {
  expect_matches_opencv(fallback_runtime());
}

TEST(BoxFilterOpenCL, MatchesOpenCV) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl);
}

TEST(BoxFilterFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat dst, ok(8, 8, CV_8UC1, cv::Scalar(1));
  auto code_of = [&](const cv::Mat& src, int k, cv::Mat& out) {
    try {
      box_filter(rt, src, out, BoxFilterParams{k});
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("box_filter"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  EXPECT_EQ(code_of(cv::Mat(), 3, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_16UC1), 3, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_8UC3), 3, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, 4, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, 0, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, 33, dst), ErrorCode::InvalidArgument);
  cv::Mat same = ok;
  EXPECT_EQ(code_of(ok, 3, same), ErrorCode::InvalidArgument);  // in place
}

}  // namespace
}  // namespace uav
