// harris_response / harris_nms: OpenCL vs fallback parity, hand cases, cv::cornerHarris, bad input.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/harris.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::random_image;

HarrisParams make(HarrisMode mode, double sigma_d, double sigma_i, double k, int block) {
  HarrisParams p;
  p.mode = mode;
  p.sigma_d = sigma_d;
  p.sigma_i = sigma_i;
  p.k = k;
  p.block_size = block;
  return p;
}

const HarrisParams kParams[] = {
    make(HarrisMode::HarmonicMean, 1.0, 1.5, 0.04, 2),
    make(HarrisMode::HarmonicMean, 0.7, 2.0, 0, 2),
    make(HarrisMode::Harris, 1.0, 1.5, 0.04, 2),
    make(HarrisMode::Harris, 1.6, 0.5, 0.06, 2),
    make(HarrisMode::OpenCV, 1, 1, 0.04, 2),
    make(HarrisMode::OpenCV, 1, 1, 0.04, 1),
    make(HarrisMode::OpenCV, 1, 1, 0.06, 3),
    make(HarrisMode::OpenCV, 1, 1, 0.04, 7),
};

std::string name(const HarrisParams& p) {
  const char* m = p.mode == HarrisMode::Harris         ? "Harris"
                  : p.mode == HarrisMode::HarmonicMean ? "HarmonicMean"
                                                       : "OpenCV";
  return std::string(m) + " sd=" + std::to_string(p.sigma_d) + " si=" + std::to_string(p.sigma_i) +
         " k=" + std::to_string(p.k) + " b=" + std::to_string(p.block_size);
}

cv::Mat run(Runtime& rt, const cv::Mat& src, const HarrisParams& p) {
  cv::Mat dst;
  harris_response(rt, src, dst, p);
  return dst;
}

double range_of(const cv::Mat& m) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(m, &lo, &hi);
  return std::max({std::abs(lo), std::abs(hi), 1e-30});
}

std::string corners_mismatch(const std::vector<Corner>& a, const std::vector<Corner>& b) {
  if (a.size() != b.size())
    return std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " corners";
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].score != b[i].score)
      return "corner " + std::to_string(i) + ": (" + std::to_string(a[i].x) + "," +
             std::to_string(a[i].y) + ") vs (" + std::to_string(b[i].x) + "," +
             std::to_string(b[i].y) + ")";
  return "";
}

TEST(HarrisOpenCL, ParityAllModes) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes())
    for (const auto& p : kParams) {
      SCOPED_TRACE(s.name() + " " + name(p));
      cv::Mat src = random_image(s, CV_32FC1, 23, 0, 1);
      cv::Mat ref = run(fallback_runtime(), src, p), got = run(*cl, src, p);
      // Exact in practice (checked first, cheaply); the float class is the contract.
      if (!testkit::exact_mismatch(got, ref).empty()) {
        EXPECT_EQ(testkit::float_mismatch(got, ref, 1e-5, 1e-5 * range_of(ref)), "");
      }
    }
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(HarrisOpenCL, NmsParityWithTies) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes()) {
    SCOPED_TRACE(s.name());
    // Few distinct values: many equal neighbours exercise the tie rule on both backends.
    cv::Mat r = random_image(s, CV_32FC1, 31, 0, 6);
    for (int y = 0; y < r.rows; ++y)
      for (int x = 0; x < r.cols; ++x) r.at<float>(y, x) = std::floor(r.at<float>(y, x));
    for (float t : {-1.0f, 2.0f, 4.5f}) {
      const auto want = harris_nms(fallback_runtime(), r, t);
      EXPECT_EQ(corners_mismatch(harris_nms(*cl, r, t), want), "") << "threshold " << t;
    }
    cv::Mat smooth = run(fallback_runtime(), random_image(s, CV_32FC1, 7, 0, 1), kParams[0]);
    EXPECT_EQ(corners_mismatch(harris_nms(*cl, smooth, 1e-4f),
                               harris_nms(fallback_runtime(), smooth, 1e-4f)),
              "");
  }
}

TEST(HarrisFallback, ConstantGivesZero) {
  cv::Mat c(23, 37, CV_32FC1, cv::Scalar(0.7));
  for (const auto& p : kParams) {
    cv::Mat r = run(fallback_runtime(), c, p);
    EXPECT_EQ(cv::countNonZero(r != 0), 0) << name(p);
  }
}

void expect_square_corners(Runtime& rt) {
  // White square [20, 44) x [16, 40) on black: its corners lie between pixels, at
  // (19.5, 15.5), (43.5, 15.5), (19.5, 39.5), (43.5, 39.5).
  cv::Mat img = cv::Mat::zeros(60, 64, CV_32FC1);
  img(cv::Rect(20, 16, 24, 24)).setTo(1.0);
  for (HarrisMode m : {HarrisMode::HarmonicMean, HarrisMode::Harris, HarrisMode::OpenCV}) {
    HarrisParams p;
    p.mode = m;
    cv::Mat r = run(rt, img, p);
    auto corners = harris_nms(rt, r, 0.0f);
    ASSERT_GE(corners.size(), 4u) << name(p);
    for (int i = 0; i < 4; ++i) {
      const float cx = corners[i].x < 32 ? 19.5f : 43.5f, cy = corners[i].y < 28 ? 15.5f : 39.5f;
      // The maximum of a sharp corner's response sits about a pixel inside the corner.
      EXPECT_LE(std::abs(corners[i].x - cx), 2.0f) << name(p) << " corner " << i;
      EXPECT_LE(std::abs(corners[i].y - cy), 2.0f) << name(p) << " corner " << i;
      for (int j = 0; j < i; ++j)  // four different corners
        EXPECT_GT(std::abs(corners[i].x - corners[j].x) + std::abs(corners[i].y - corners[j].y),
                  10.0f);
    }
    // The square's edges and inside are no corners: the 5th corner (if any) is much weaker.
    if (corners.size() > 4) {
      EXPECT_LT(corners[4].score, 0.5f * corners[3].score) << name(p);
    }
  }
}

TEST(HarrisFallback, WhiteSquareCornersAreTheMaxima) {
  expect_square_corners(fallback_runtime());
}

TEST(HarrisOpenCL, WhiteSquareCornersAreTheMaxima) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_square_corners(*cl);
}

TEST(HarrisFallback, NmsTieRuleAndOrder) {
  Runtime& rt = fallback_runtime();
  cv::Mat r = cv::Mat::zeros(6, 8, CV_32FC1);
  r.at<float>(1, 1) = 5;  // a horizontal plateau pair: the later pixel (2, 1) wins
  r.at<float>(1, 2) = 5;
  r.at<float>(4, 5) = 3;  // a vertical pair: (5, 4) before (5, 5); the later wins
  r.at<float>(5, 5) = 3;
  r.at<float>(0, 7) = 5;  // image corner: neighbours outside are ignored; ties (2,1) on score
  r.at<float>(3, 0) = 1;  // equal to the threshold: not a corner
  auto c = harris_nms(rt, r, 1.0f);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].x, 7);  // score 5 at y = 0 before score 5 at y = 1
  EXPECT_EQ(c[0].y, 0);
  EXPECT_EQ(c[1].x, 2);
  EXPECT_EQ(c[1].y, 1);
  EXPECT_EQ(c[1].score, 5);
  EXPECT_EQ(c[2].x, 5);
  EXPECT_EQ(c[2].y, 5);
  EXPECT_EQ(harris_nms(rt, r, 0.5f).size(), 4u);  // (0, 3) once below the threshold
  EXPECT_TRUE(harris_nms(rt, r, 5.0f).empty());   // strictly greater than the threshold
  // A plateau gives its last pixel in raster order: a flat image above the threshold gives
  // one corner, at the bottom-right pixel; below the threshold none.
  auto flat = harris_nms(rt, cv::Mat(5, 6, CV_32FC1, cv::Scalar(2)), 0.0f);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_EQ(flat[0].x, 5);
  EXPECT_EQ(flat[0].y, 4);
  EXPECT_TRUE(harris_nms(rt, cv::Mat(5, 6, CV_32FC1, cv::Scalar(2)), 2.0f).empty());
}

void expect_matches_corner_harris(Runtime& rt) {
  for (const auto& s : parity_sizes())
    for (const auto& p : kParams) {
      if (p.mode != HarrisMode::OpenCV) continue;
      SCOPED_TRACE(s.name() + " " + name(p));
      cv::Mat src = random_image(s, CV_32FC1, 41, 0, 1), ref;
      cv::cornerHarris(src, ref, p.block_size, 3, p.k,
                       cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
      EXPECT_EQ(testkit::float_mismatch(run(rt, src, p), ref, 1e-4, 1e-4 * range_of(ref)), "");
      if (s.width > 1000) continue;  // the scene at 631x479 is enough
      cv::Mat scene;
      testkit::scene_image({s.width, s.height}, 5).convertTo(scene, CV_32F, 1.0 / 255);
      cv::cornerHarris(scene, ref, p.block_size, 3, p.k, cv::BORDER_REFLECT_101);
      EXPECT_EQ(testkit::float_mismatch(run(rt, scene, p), ref, 1e-4, 1e-4 * range_of(ref)), "");
    }
}

TEST(HarrisFallback, OpenCVModeMatchesCornerHarris) {
  expect_matches_corner_harris(fallback_runtime());
}

TEST(HarrisOpenCL, OpenCVModeMatchesCornerHarris) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_corner_harris(*cl);
}

TEST(HarrisFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat dst, ok(8, 8, CV_32FC1, cv::Scalar(1));
  auto code_of = [&](const cv::Mat& src, const HarrisParams& p, cv::Mat& out) {
    try {
      harris_response(rt, src, out, p);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("harris_response"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  const HarrisParams def;
  EXPECT_EQ(code_of(cv::Mat(), def, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_8UC1), def, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, make(HarrisMode::Harris, 0, 1.5, 0.04, 2), dst),
            ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, make(HarrisMode::HarmonicMean, 1, -1, 0.04, 2), dst),
            ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, make(HarrisMode::Harris, 1, 1.5, -0.1, 2), dst),
            ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, make(HarrisMode::OpenCV, 1, 1, 0.04, 0), dst), ErrorCode::InvalidArgument);
  HarrisParams ap = make(HarrisMode::OpenCV, 1, 1, 0.04, 2);
  ap.aperture = 5;
  EXPECT_EQ(code_of(ok, ap, dst), ErrorCode::InvalidArgument);
  cv::Mat same = ok;
  EXPECT_EQ(code_of(ok, def, same), ErrorCode::InvalidArgument);
  EXPECT_THROW(harris_nms(rt, cv::Mat(), 0.0f), Error);
  EXPECT_THROW(harris_nms(rt, cv::Mat(4, 4, CV_8UC1), 0.0f), Error);
  EXPECT_THROW(harris_nms(rt, ok, std::nanf("")), Error);
}

}  // namespace
}  // namespace uav
