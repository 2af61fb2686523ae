// disparity_to_depth: OpenCL vs fallback parity, hand-computed cases, OpenCV reference, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "support/test_support.hpp"
#include "uav/depth.hpp"
#include "uav/error.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;

// DepthParams set field by field (a change of the struct cannot shift a value into another
// field).
DepthParams rig(float focal_px, float baseline_m, int min_disparity) {
  DepthParams p;
  p.focal_px = focal_px;
  p.baseline_m = baseline_m;
  p.min_disparity = min_disparity;
  return p;
}

const DepthParams kParams[] = {rig(700.0f, 0.12f, 0), rig(435.2f, 0.11007f, 1), rig(1.5f, 3.0f, 5),
                               rig(2000.0f, 0.05f, -3)};

// Random x16 disparities over the whole int16 range's useful part (-64 .. 4000, i.e. up to
// 250 px) with the invalid value of every parameter set, zeros and negatives sprinkled in.
cv::Mat disparities(const testkit::GridSize& s, unsigned seed) {
  cv::Mat full(s.height + (s.padded ? 6 : 0), s.width + (s.padded ? 13 : 0), CV_16SC1);
  cv::RNG rng(seed);
  rng.fill(full, cv::RNG::UNIFORM, -64, 4000);
  const short special[] = {0, -16, 64, 16, 1, -1, -64, 32767, -32768};
  for (int i = 0; i < int(full.total() / 6) + 1; ++i)
    full.at<short>(rng.uniform(0, full.rows), rng.uniform(0, full.cols)) =
        special[rng.uniform(0, 9)];
  return s.padded ? full(cv::Rect(5, 3, s.width, s.height)) : full;
}

cv::Mat run(Runtime& rt, const cv::Mat& d, const DepthParams& p) {
  cv::Mat z;
  disparity_to_depth(rt, d, z, p);
  return z;
}

double max_depth(const DepthParams& p) {
  return double(p.focal_px) * p.baseline_m * 16.0;  // at d = 1 (1/16 px)
}

// Exact: the band masks downstream threshold this depth, so the devices must agree bit for
// bit (the division is correctly rounded everywhere, see uav/depth.hpp).
TEST(DepthOpenCL, ParityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes()) {
    cv::Mat d = disparities(s, 17);
    for (const auto& p : kParams) {
      SCOPED_TRACE(s.name() + " min_disparity=" + std::to_string(p.min_disparity));
      EXPECT_EQ(testkit::exact_mismatch(run(*cl, d, p), run(fallback_runtime(), d, p)), "");
    }
  }
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

// Every 16-bit disparity, for focal lengths and baselines whose f B is not a round number:
// the correctly rounded quotient on the device equals the fallback's in every case.
TEST(DepthOpenCL, EveryDisparityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  cv::Mat d(256, 256, CV_16SC1);
  for (int i = 0; i < 65536; ++i) d.at<short>(i / 256, i % 256) = short(i - 32768);
  for (const DepthParams& p :
       {rig(458.654f, 0.110074f, 0), rig(718.856f, 0.537166f, -5), rig(3.3f, 7.1f, 3)}) {
    SCOPED_TRACE(std::to_string(p.focal_px) + " px, " + std::to_string(p.baseline_m) + " m");
    const cv::Mat z = run(fallback_runtime(), d, p);
    EXPECT_EQ(testkit::exact_mismatch(run(*cl, d, p), z), "");
    EXPECT_GT(cv::countNonZero(z), 32000);  // the valid half was compared, not zeros
  }
}

TEST(DepthFallback, HandComputed) {
  Runtime& rt = fallback_runtime();
  // f B = 100 * 0.5 = 50 m px; d = 10 px (160) -> 5 m; 0.5 px (8) -> 100 m.
  cv::Mat d = (cv::Mat_<short>(1, 7) << 160, 8, 0, -16, -32, 1, 16 * 250);
  cv::Mat z = run(rt, d, rig(100.0f, 0.5f, -1));  // invalid value -32
  EXPECT_FLOAT_EQ(z.at<float>(0, 0), 5.0f);
  EXPECT_FLOAT_EQ(z.at<float>(0, 1), 100.0f);
  EXPECT_EQ(z.at<float>(0, 2), 0.0f);
  EXPECT_EQ(z.at<float>(0, 3), 0.0f);  // negative
  EXPECT_EQ(z.at<float>(0, 4), 0.0f);  // invalid
  EXPECT_FLOAT_EQ(z.at<float>(0, 5), 800.0f);
  EXPECT_FLOAT_EQ(z.at<float>(0, 6), 0.2f);
  // min_disparity 5: invalid value 64 (4 px) is positive and still 0; 80 (5 px) -> 10 m.
  cv::Mat e = (cv::Mat_<short>(1, 3) << 64, 80, 63);
  cv::Mat ze = run(rt, e, rig(100.0f, 0.5f, 5));
  EXPECT_EQ(ze.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(ze.at<float>(0, 1), 10.0f);
  EXPECT_FLOAT_EQ(ze.at<float>(0, 2), 50.0f * 16.0f / 63.0f);
}

// OpenCV: disparity as float (d / 16), then cv::divide(f B, disparity), masked to the valid
// pixels: the same expression, so equal to rounding.
void expect_matches_opencv(Runtime& rt) {
  for (const auto& s : parity_sizes()) {
    cv::Mat d = disparities(s, 23);
    for (const auto& p : kParams) {
      SCOPED_TRACE(s.name() + " min_disparity=" + std::to_string(p.min_disparity));
      cv::Mat disp, ref, valid;
      d.convertTo(disp, CV_32F, 1.0 / 16.0);
      cv::divide(double(p.focal_px * p.baseline_m), disp, ref);
      valid = (d > 0) & (d != (p.min_disparity - 1) * 16);
      cv::Mat masked = cv::Mat::zeros(d.size(), CV_32FC1);
      ref.copyTo(masked, valid);
      EXPECT_EQ(testkit::float_mismatch(run(rt, d, p), masked, 1e-5, 1e-5 * max_depth(p)), "");
    }
  }
}

TEST(DepthFallback, MatchesOpenCV) {
  expect_matches_opencv(fallback_runtime());
}

TEST(DepthOpenCL, MatchesOpenCV) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl);
}

TEST(DepthFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat ok(8, 8, CV_16SC1, cv::Scalar(160));
  const DepthParams good = rig(700.0f, 0.12f, 0);
  const auto edited = [&](const std::function<void(DepthParams&)>& edit) {
    DepthParams p = good;
    edit(p);
    return p;
  };
  auto expect_rejected = [&](const cv::Mat& d, const DepthParams& p, const char* arg,
                             cv::Mat* out = nullptr) {
    cv::Mat z;
    try {
      disparity_to_depth(rt, d, out ? *out : z, p);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("disparity_to_depth"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  expect_rejected(cv::Mat(), good, "disp16");
  expect_rejected(cv::Mat(8, 8, CV_16UC1), good, "disp16");
  expect_rejected(cv::Mat(8, 8, CV_32FC1), good, "disp16");
  expect_rejected(ok, edited([](DepthParams& p) { p.focal_px = 0; }), "focal_px");
  expect_rejected(ok, edited([](DepthParams& p) { p.focal_px = -5; }), "focal_px");
  expect_rejected(ok, edited([&](DepthParams& p) { p.focal_px = nan; }), "focal_px");
  expect_rejected(ok, edited([](DepthParams& p) { p.baseline_m = 0; }), "baseline_m");
  expect_rejected(ok, edited([&](DepthParams& p) { p.baseline_m = inf; }), "baseline_m");
  expect_rejected(ok, edited([](DepthParams& p) { p.focal_px = p.baseline_m = 3e38f; }),
                  "focal_px * baseline_m");
  expect_rejected(ok, edited([](DepthParams& p) { p.min_disparity = 3000; }), "min_disparity");
  expect_rejected(ok, edited([](DepthParams& p) { p.min_disparity = -2048; }), "min_disparity");
  cv::Mat same = ok;
  expect_rejected(ok, good, "dst", &same);
}

}  // namespace
}  // namespace uav
