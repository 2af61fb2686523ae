// gaussian_blur: OpenCL vs fallback parity, hand-computed cases, OpenCV reference, bad input.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/gaussian.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::random_image;

// Awkward parameters: tiny and large kernels, explicit and default sizes, both borders.
const GaussianParams kParams[] = {
    {0.8, 0, Border::Replicate},   {1.6, 0, Border::Reflect101}, {1.0, 3, Border::Replicate},
    {2.5, 31, Border::Reflect101}, {0.5, 1, Border::Replicate},  {4.0, 0, Border::Replicate},
};

std::string name(const GaussianParams& p) {
  return "sigma=" + std::to_string(p.sigma) + " k=" + std::to_string(p.ksize) +
         (p.border == Border::Replicate ? " replicate" : " reflect101");
}

cv::Mat run(Runtime& rt, const cv::Mat& src, const GaussianParams& p) {
  cv::Mat dst;
  gaussian_blur(rt, src, dst, p);
  return dst;
}

TEST(GaussianOpenCL, ParityF32) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes())
    for (const auto& p : kParams) {
      SCOPED_TRACE(s.name() + " " + name(p));
      cv::Mat src = random_image(s, CV_32FC1, 17, -5, 20);
      cv::Mat got = run(*cl, src, p), want = run(fallback_runtime(), src, p);
      // Exact in practice (checked first, cheaply); the float class is the contract.
      if (!testkit::exact_mismatch(got, want).empty()) {
        EXPECT_EQ(testkit::float_mismatch(got, want, 1e-5, 1e-5 * 25), "");
      }
    }
  EXPECT_GT(cl->stats().opencl_ops, 0u);
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(GaussianFallback, KernelIsOpenCVsFloatKernel) {
  for (double sigma : {0.3, 0.8, 1.0, 1.6, 2.45, 7.0})
    for (int k : {0, 1, 3, 7, 15, 31}) {
      const std::vector<float> w = gaussian_kernel(sigma, k);
      const int kk = k == 0 ? gaussian_ksize(sigma) : k;
      ASSERT_EQ(int(w.size()), kk);
      cv::Mat ref = cv::getGaussianKernel(kk, sigma, CV_32F);
      for (int j = 0; j < kk; ++j) {
        EXPECT_EQ(w[j], ref.at<float>(j)) << "sigma=" << sigma << " k=" << kk << " j=" << j;
        EXPECT_EQ(w[j], w[kk - 1 - j]);
      }
    }
  EXPECT_EQ(gaussian_ksize(1.6), 15);
  EXPECT_EQ(gaussian_ksize(1.0), 9);
}

TEST(GaussianFallback, HandComputedConstantDeltaRamp) {
  Runtime& rt = fallback_runtime();
  for (Border b : {Border::Replicate, Border::Reflect101}) {
    // Constant stays constant, borders included (the weights sum to 1 within float rounding).
    cv::Mat c(9, 23, CV_32FC1, cv::Scalar(3.25));
    GaussianParams cp;
    cp.sigma = 1.6;
    cp.border = b;
    cv::Mat dc = run(rt, c, cp);
    EXPECT_EQ(testkit::float_mismatch(dc, c, 1e-6, 0), "");
    // A delta far from the borders gives the outer product of the kernel, exactly: only one
    // term of each sum is non-zero.
    GaussianParams p;
    p.sigma = 1.3;
    p.ksize = 11;
    p.border = b;
    const std::vector<float> w = gaussian_kernel(p.sigma, p.ksize);
    cv::Mat delta = cv::Mat::zeros(21, 25, CV_32FC1);
    delta.at<float>(10, 12) = 1.0f;
    cv::Mat d = run(rt, delta, p);
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) {
        const int i = y - 10 + 5, j = x - 12 + 5;
        const float want = (i >= 0 && i < 11 && j >= 0 && j < 11) ? w[i] * w[j] : 0.0f;
        ASSERT_EQ(d.at<float>(y, x), want) << x << "," << y;
      }
  }
  // Ramp v = x: a symmetric kernel keeps it where the window fits; replicate bends it at x = 0.
  cv::Mat ramp(7, 40, CV_32FC1);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = float(x);
  GaussianParams unit;  // sigma 1, ksize from sigma, border replicate
  cv::Mat r = run(rt, ramp, unit);
  EXPECT_NEAR(r.at<float>(3, 20), 20.0f, 1e-4);
  EXPECT_GT(r.at<float>(3, 0), 0.1f);  // neighbours 0, 0, 0 | 0 1 2 ...: the mean is above 0
  unit.border = Border::Reflect101;
  cv::Mat r101 = run(rt, ramp, unit);
  EXPECT_GT(r101.at<float>(3, 0), r.at<float>(3, 0));  // 2 1 | 0 1 2: larger still
}

void expect_matches_opencv(Runtime& rt) {
  for (const auto& s : parity_sizes())
    for (const auto& p : kParams) {
      SCOPED_TRACE(s.name() + " " + name(p));
      cv::Mat src = random_image(s, CV_32FC1, 5, 0, 10), ref;
      const int k = p.ksize == 0 ? gaussian_ksize(p.sigma) : p.ksize;
      const int border =
          p.border == Border::Replicate ? cv::BORDER_REPLICATE : cv::BORDER_REFLECT_101;
      cv::GaussianBlur(src, ref, cv::Size(k, k), p.sigma, p.sigma, border | cv::BORDER_ISOLATED);
      EXPECT_EQ(testkit::float_mismatch(run(rt, src, p), ref, 1e-5, 1e-5 * 10), "");
    }
}

TEST(GaussianFallback, MatchesOpenCV) {
  expect_matches_opencv(fallback_runtime());
}

TEST(GaussianOpenCL, MatchesOpenCV) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl);
}

TEST(GaussianFallback, ResultDoesNotDependOnThreads) {
  // The fallback splits rows into bands by image height; the top rows of a shorter strip are
  // computed under another split and must be bit-identical.
  cv::Mat src = random_image({1280, 720, false}, CV_32FC1, 3, 0, 1);
  GaussianParams p;
  p.sigma = 2.0;  // ksize from sigma, border replicate
  cv::Mat whole = run(fallback_runtime(), src, p);
  const int r = gaussian_ksize(p.sigma) / 2;
  cv::Mat top = run(fallback_runtime(), src.rowRange(0, 100 + r).clone(), p);
  EXPECT_EQ(testkit::exact_mismatch(whole.rowRange(0, 100), top.rowRange(0, 100)), "");
}

TEST(GaussianFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat dst, ok(8, 8, CV_32FC1, cv::Scalar(1));
  auto code_of = [&](const cv::Mat& src, GaussianParams p, cv::Mat& out) {
    try {
      gaussian_blur(rt, src, out, p);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("gaussian_blur"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  EXPECT_EQ(code_of(cv::Mat(), {}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_8UC1), {}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_32FC3), {}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, {0.0}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, {-1.0}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, {std::nan("")}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, {1.0, 4}, dst), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(ok, {1.0, -3}, dst), ErrorCode::InvalidArgument);
  cv::Mat same = ok;
  EXPECT_EQ(code_of(ok, {1.0}, same), ErrorCode::InvalidArgument);  // in place
  EXPECT_THROW(gaussian_kernel(0.0, 3), Error);
  EXPECT_THROW(gaussian_kernel(1.0, 2), Error);
}

}  // namespace
}  // namespace uav
