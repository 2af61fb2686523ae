// threshold: OpenCL vs fallback parity, hand-computed cases, OpenCV reference, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/threshold.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::random_image;

ThresholdParams make(ThresholdMode mode, float thresh, float lo = 0, float hi = 0,
                     std::uint8_t max_value = 255) {
  ThresholdParams p;
  p.mode = mode;
  p.thresh = thresh;
  p.lo = lo;
  p.hi = hi;
  p.max_value = max_value;
  return p;
}

std::string describe(const ThresholdParams& p) {
  return "mode=" + std::to_string(int(p.mode)) + " t=" + std::to_string(p.thresh) +
         " lo=" + std::to_string(p.lo) + " hi=" + std::to_string(p.hi) +
         " max=" + std::to_string(int(p.max_value));
}

// Levels on, between and beyond the u8 values, empty and inverted bands.
const std::vector<ThresholdParams>& u8_params() {
  static const std::vector<ThresholdParams> v{make(ThresholdMode::Binary, 127.5f),
                                              make(ThresholdMode::Binary, 0),
                                              make(ThresholdMode::Binary, -3, 0, 0, 7),
                                              make(ThresholdMode::Binary, 254.9f),
                                              make(ThresholdMode::Binary, 300),
                                              make(ThresholdMode::BinaryInv, 100),
                                              make(ThresholdMode::BinaryInv, 99.5f, 0, 0, 1),
                                              make(ThresholdMode::BinaryInv, -0.5f),
                                              make(ThresholdMode::Band, 0, 50, 200),
                                              make(ThresholdMode::Band, 0, 50.5f, 199.5f),
                                              make(ThresholdMode::Band, 0, 200, 50),
                                              make(ThresholdMode::Band, 0, -10, 256, 128),
                                              make(ThresholdMode::ValidCloser, 128),
                                              make(ThresholdMode::ValidCloser, 0.5f),
                                              make(ThresholdMode::ValidCloser, 1000, 0, 0, 42)};
  return v;
}

const std::vector<ThresholdParams>& f32_params() {
  static const std::vector<ThresholdParams> v{
      make(ThresholdMode::Binary, 2.5f),        make(ThresholdMode::Binary, 0, 0, 0, 9),
      make(ThresholdMode::BinaryInv, 4.5f),     make(ThresholdMode::BinaryInv, -1),
      make(ThresholdMode::Band, 0, 2.0f, 4.5f), make(ThresholdMode::Band, 0, 4.5f, 2.0f),
      make(ThresholdMode::ValidCloser, 2.0f),   make(ThresholdMode::ValidCloser, 4.5f, 0, 0, 1),
      make(ThresholdMode::ValidCloser, -1.0f)};
  return v;
}

// Uniform in [-2, 8) with exact levels, zeros, NaN and infinities sprinkled in.
cv::Mat f32_input(const testkit::GridSize& s, unsigned seed) {
  cv::Mat m = random_image(s, CV_32FC1, seed, -2, 8);
  const float special[] = {0.0f,
                           2.0f,
                           4.5f,
                           2.5f,
                           -1.0f,
                           std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity()};
  cv::RNG rng(seed + 100);
  for (int i = 0; i < int(m.total() / 8) + 1; ++i)
    m.at<float>(rng.uniform(0, m.rows), rng.uniform(0, m.cols)) = special[rng.uniform(0, 8)];
  return m;
}

cv::Mat run(Runtime& rt, const cv::Mat& src, const ThresholdParams& p) {
  cv::Mat dst;
  threshold(rt, src, dst, p);
  return dst;
}

TEST(ThresholdOpenCL, ParityU8Exact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes()) {
    cv::Mat src = random_image(s, CV_8UC1, 21);
    for (const auto& p : u8_params()) {
      SCOPED_TRACE(s.name() + " " + describe(p));
      EXPECT_EQ(testkit::exact_mismatch(run(*cl, src, p), run(fallback_runtime(), src, p)), "");
    }
  }
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(ThresholdOpenCL, ParityF32Exact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes()) {
    cv::Mat src = f32_input(s, 5);
    for (const auto& p : f32_params()) {
      SCOPED_TRACE(s.name() + " " + describe(p));
      EXPECT_EQ(testkit::exact_mismatch(run(*cl, src, p), run(fallback_runtime(), src, p)), "");
    }
  }
}

TEST(ThresholdFallback, HandComputedRampAndSpecialValues) {
  Runtime& rt = fallback_runtime();
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int x = 0; x < 256; ++x) ramp.at<uchar>(0, x) = uchar(x);
  auto count = [&](const ThresholdParams& p) { return cv::countNonZero(run(rt, ramp, p)); };
  EXPECT_EQ(count(make(ThresholdMode::Binary, 127.5f)), 128);       // 128..255
  EXPECT_EQ(count(make(ThresholdMode::Binary, 128)), 127);          // 129..255
  EXPECT_EQ(count(make(ThresholdMode::BinaryInv, 128)), 129);       // 0..128
  EXPECT_EQ(count(make(ThresholdMode::Band, 0, 10, 20)), 10);       // 10..19
  EXPECT_EQ(count(make(ThresholdMode::Band, 0, 9.5f, 19.5f)), 10);  // 10..19
  EXPECT_EQ(count(make(ThresholdMode::Band, 0, 20, 10)), 0);
  EXPECT_EQ(count(make(ThresholdMode::ValidCloser, 5)), 4);  // 1..4
  EXPECT_EQ(count(make(ThresholdMode::Binary, -1)), 256);
  cv::Mat out = run(rt, ramp, make(ThresholdMode::Binary, 200, 0, 0, 17));
  EXPECT_EQ(out.at<uchar>(0, 200), 0);
  EXPECT_EQ(out.at<uchar>(0, 201), 17);

  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  cv::Mat f = (cv::Mat_<float>(1, 8) << 0.0f, 1.0f, 2.0f, 2.0001f, nan, inf, -inf, -0.5f);
  auto row = [&](const ThresholdParams& p) {
    cv::Mat d = run(rt, f, p);
    std::string s;
    for (int x = 0; x < d.cols; ++x) s += d.at<uchar>(0, x) ? '1' : '0';
    return s;
  };
  EXPECT_EQ(row(make(ThresholdMode::Binary, 2.0f)), "00010100");
  EXPECT_EQ(row(make(ThresholdMode::BinaryInv, 2.0f)), "11100011");  // NaN -> 0
  EXPECT_EQ(row(make(ThresholdMode::Band, 0, 1.0f, 2.0001f)), "01100000");
  EXPECT_EQ(row(make(ThresholdMode::ValidCloser, 2.0f)), "01000000");
  EXPECT_EQ(row(make(ThresholdMode::ValidCloser, 1e30f)), "01110000");
}

// OpenCV: cv::threshold for Binary / BinaryInv; cv::inRange (closed) for the half-open band
// (u8: hi - 1 for integer hi; f32: the float just below hi); cv::compare for ValidCloser.
cv::Mat opencv_threshold(const cv::Mat& src, const ThresholdParams& p) {
  cv::Mat ref;
  switch (p.mode) {
    case ThresholdMode::Binary:
    case ThresholdMode::BinaryInv:
      cv::threshold(src, ref, p.thresh, 255,
                    p.mode == ThresholdMode::Binary ? cv::THRESH_BINARY : cv::THRESH_BINARY_INV);
      ref.convertTo(ref, CV_8U);
      break;
    case ThresholdMode::Band:
      if (src.depth() == CV_8U)
        cv::inRange(src, std::ceil(p.lo), std::ceil(p.hi) - 1, ref);
      else
        cv::inRange(src, p.lo, std::nextafter(p.hi, -std::numeric_limits<float>::infinity()), ref);
      break;
    case ThresholdMode::ValidCloser: {
      cv::Mat f, positive, closer;  // in float: u8 values are exact there
      src.convertTo(f, CV_32F);
      cv::compare(f, 0, positive, cv::CMP_GT);
      cv::compare(f, p.thresh, closer, cv::CMP_LT);
      ref = positive & closer;
      break;
    }
  }
  return ref & p.max_value;
}

void expect_matches_opencv(Runtime& rt) {
  for (const auto& s : parity_sizes()) {
    cv::Mat u8 = random_image(s, CV_8UC1, 4);
    for (auto p : u8_params()) {
      if (p.mode == ThresholdMode::Band) p.lo = std::round(p.lo), p.hi = std::round(p.hi);
      SCOPED_TRACE(s.name() + " u8 " + describe(p));
      EXPECT_EQ(testkit::exact_mismatch(run(rt, u8, p), opencv_threshold(u8, p)), "");
    }
    cv::Mat f = random_image(s, CV_32FC1, 6, -2, 8);  // finite: OpenCV's NaN rules vary by path
    for (const auto& p : f32_params()) {
      SCOPED_TRACE(s.name() + " f32 " + describe(p));
      EXPECT_EQ(testkit::exact_mismatch(run(rt, f, p), opencv_threshold(f, p)), "");
    }
  }
}

TEST(ThresholdFallback, MatchesOpenCV) {
  expect_matches_opencv(fallback_runtime());
}

TEST(ThresholdOpenCL, MatchesOpenCV) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl);
}

TEST(ThresholdFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat ok(8, 8, CV_8UC1, cv::Scalar(1));
  auto expect_rejected = [&](const cv::Mat& src, const ThresholdParams& p, const char* arg,
                             cv::Mat* out = nullptr) {
    cv::Mat dst;
    try {
      threshold(rt, src, out ? *out : dst, p);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("threshold"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ThresholdParams p;
  expect_rejected(cv::Mat(), p, "src");
  expect_rejected(cv::Mat(8, 8, CV_16UC1), p, "src");
  expect_rejected(cv::Mat(8, 8, CV_8UC3), p, "src");
  expect_rejected(ok, make(ThresholdMode::Binary, nan), "thresh");
  expect_rejected(ok, make(ThresholdMode::ValidCloser, INFINITY), "thresh");
  expect_rejected(ok, make(ThresholdMode::Band, 0, nan, 1), "lo");
  expect_rejected(ok, make(ThresholdMode::Band, 0, 0, -INFINITY), "hi");
  expect_rejected(ok, make(static_cast<ThresholdMode>(9), 1), "mode");
  cv::Mat same = ok;
  expect_rejected(ok, p, "dst", &same);
}

}  // namespace
}  // namespace uav
