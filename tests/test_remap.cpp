// remap_bilinear: OpenCL vs fallback parity, hand-computed cases, cv::remap reference, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/remap.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::GridSize;
using testkit::parity_sizes;
using testkit::random_image;

struct Maps {
  cv::Mat x, y;
};

cv::Mat run(Runtime& rt, const cv::Mat& src, const Maps& m) {
  cv::Mat dst;
  remap_bilinear(rt, src, m.x, m.y, dst);
  return dst;
}

/// A real rectification map (made-up K, D, R, P) for an image of `size`.
Maps rectification_maps(cv::Size size) {
  const double f = 0.9 * size.width + 1;
  const cv::Matx33d k(f, 0, size.width / 2.0, 0, f * 1.01, size.height / 2.0, 0, 0, 1);
  const cv::Matx<double, 1, 5> dist(-0.28, 0.09, 0.001, -0.0007, -0.01);
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), r);
  const cv::Matx34d p(f * 0.95, 0, size.width / 2.0 + 3, 0, 0, f * 0.95, size.height / 2.0 - 2, 0,
                      0, 0, 1, 0);
  Maps m;
  cv::initUndistortRectifyMap(k, dist, r, p, size, CV_32FC1, m.x, m.y);
  return m;
}

/// Uniform random coordinates reaching 20 px beyond the source, plus (when `specials`) NaN,
/// infinities, huge values and exact rounding ties (k + 1/64) sprinkled in.
Maps random_maps(cv::Size out, cv::Size src, unsigned seed, bool specials) {
  cv::RNG rng(seed);
  Maps m{cv::Mat(out, CV_32FC1), cv::Mat(out, CV_32FC1)};
  rng.fill(m.x, cv::RNG::UNIFORM, -20.0, src.width + 20.0);
  rng.fill(m.y, cv::RNG::UNIFORM, -20.0, src.height + 20.0);
  const float inf = std::numeric_limits<float>::infinity();
  const float odd[] = {std::nanf(""), inf, -inf, 1e9f, -1e9f, 65535.9f, -0.5f, 65536.0f * 32};
  for (int i = 0; i < out.area() / 7; ++i) {
    const int x = rng.uniform(0, out.width), y = rng.uniform(0, out.height);
    const int kind = rng.uniform(0, 3);
    float& v = rng.uniform(0, 2) ? m.x.at<float>(y, x) : m.y.at<float>(y, x);
    if (kind == 0 && specials)
      v = odd[rng.uniform(0, 8)];
    else if (kind == 1)
      v = float(rng.uniform(-2, std::max(src.width, src.height) + 2)) + 1.0f / 64 +
          float(rng.uniform(0, 32)) / 32;  // ties of the x32 rounding
  }
  return m;
}

TEST(RemapOpenCL, ParityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  unsigned seed = 3;
  for (const auto& s : parity_sizes()) {
    SCOPED_TRACE(s.name());
    const cv::Mat src = random_image(s, CV_8UC1, ++seed);
    for (const Maps& m :
         {rectification_maps(src.size()), random_maps(src.size(), src.size(), seed, true),
          random_maps(cv::Size(37, 11), src.size(), seed + 50, true)})
      EXPECT_EQ(testkit::exact_mismatch(run(*cl, src, m), run(fallback_runtime(), src, m)), "");
  }
  EXPECT_GT(cl->stats().opencl_ops, 0u);
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(RemapFallback, HandComputedCases) {
  Runtime& rt = fallback_runtime();
  cv::Mat src(4, 5, CV_8UC1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) src.at<uchar>(y, x) = uchar(10 * x + 60 * y + 1);
  Maps id{cv::Mat(4, 5, CV_32FC1), cv::Mat(4, 5, CV_32FC1)};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      id.x.at<float>(y, x) = float(x);
      id.y.at<float>(y, x) = float(y);
    }
  EXPECT_EQ(testkit::exact_mismatch(run(rt, src, id), src), "");  // identity
  // One output pixel per case: (map x, map y) -> expected value.
  struct One {
    float x, y;
    int expected;
  };
  const One cases[] = {
      {1.5f, 0.0f, (11 + 21 + 1) / 2},  // halfway: (512 (a + b) + 512) >> 10
      {1.0f, 0.5f, (11 + 71 + 1) / 2},  // vertical halfway
      {1.25f, 2.75f, (24 * 8 * 131 + 8 * 8 * 141 + 24 * 24 * 191 + 8 * 24 * 201 + 512) >> 10},
      {-0.5f, 0.0f, (512 * 1 + 512) >> 10},   // left tap outside contributes 0
      {4.5f, 3.0f, (512 * 221 + 512) >> 10},  // right tap outside
      {-1.0f, 0.0f, 0},                       // fully outside
      {1.0f + 1.0f / 64, 0.0f, 11},           // x32 = 32.5 -> 32 (tie to even)
      {1.0f + 3.0f / 64, 0.0f, (30 * 32 * 11 + 2 * 32 * 21 + 512) >> 10},  // 33.5 -> 34
      {std::nanf(""), 1.0f, 0},                                            // not a coordinate
      {1e9f, 1.0f, 0},
  };
  for (const One& c : cases) {
    Maps m{cv::Mat(1, 1, CV_32FC1, cv::Scalar(c.x)), cv::Mat(1, 1, CV_32FC1, cv::Scalar(c.y))};
    EXPECT_EQ(int(run(rt, src, m).at<uchar>(0, 0)), c.expected) << c.x << "," << c.y;
  }
}

void expect_matches_opencv(Runtime& rt) {
  unsigned seed = 40;
  for (const auto& s : parity_sizes()) {
    SCOPED_TRACE(s.name());
    const cv::Mat src = random_image(s, CV_8UC1, ++seed);
    for (const Maps& m :
         {rectification_maps(src.size()), random_maps(src.size(), src.size(), seed, false)}) {
      cv::Mat ref;
      cv::remap(src, ref, m.x, m.y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      const cv::Mat ours = run(rt, src, m);
      EXPECT_LE(testkit::max_abs_diff(ours, ref), 1.0);
      cv::Mat diff = ours != ref;
      EXPECT_LE(cv::countNonZero(diff), int(src.total() / 1000)) << "pixels off by one";
    }
  }
}

TEST(RemapFallback, MatchesOpenCV) {
  expect_matches_opencv(fallback_runtime());
}

TEST(RemapOpenCL, MatchesOpenCV) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl);
}

TEST(RemapFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  const cv::Mat src(8, 8, CV_8UC1, cv::Scalar(1)), mx(6, 7, CV_32FC1, cv::Scalar(1));
  auto check = [&](const cv::Mat& s, const cv::Mat& x, const cv::Mat& y, const char* arg) {
    cv::Mat out;
    try {
      remap_bilinear(rt, s, x, y, out);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("remap"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  check(cv::Mat(), mx, mx, "src");
  check(cv::Mat(8, 8, CV_32FC1), mx, mx, "src");
  check(src, cv::Mat(), mx, "map_x");
  check(src, cv::Mat(6, 7, CV_16SC2), mx, "map_x");
  check(src, mx, cv::Mat(6, 7, CV_64FC1), "map_y");
  check(src, mx, cv::Mat(7, 6, CV_32FC1), "map_y");
  const cv::Mat m8(8, 8, CV_32FC1, cv::Scalar(2));
  cv::Mat alias = src;  // same size as the output: would be written in place
  EXPECT_THROW(remap_bilinear(rt, src, m8, m8, alias), Error);
}

}  // namespace
}  // namespace uav
