// sift_scale_space / mops_pyramid: OpenCL vs fallback parity, structure and hand cases, an
// OpenCV chain (resize + GaussianBlur + subtract) as reference, DoG blob scale, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/gaussian.hpp"
#include "uav/pyramid.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::random_image;

SiftScaleSpaceParams sift(int intervals, double assumed, bool upsample, int octaves) {
  SiftScaleSpaceParams p;
  p.intervals = intervals;
  p.assumed_blur = assumed;
  p.upsample = upsample;
  p.octaves = octaves;
  return p;
}

// Exact first (cheap), the float tolerance only where that fails.
std::string compare(const cv::Mat& a, const cv::Mat& b, double abs) {
  if (testkit::exact_mismatch(a, b).empty()) return "";
  return testkit::float_mismatch(a, b, 1e-5, abs);
}

std::string compare_space(const ScaleSpace& a, const ScaleSpace& b, double abs) {
  if (a.gaussians.size() != b.gaussians.size()) return "octave counts differ";
  for (std::size_t o = 0; o < a.gaussians.size(); ++o) {
    for (std::size_t i = 0; i < b.gaussians[o].size(); ++i) {
      const std::string m = compare(a.gaussians[o][i], b.gaussians[o][i], abs);
      if (!m.empty()) return "G[" + std::to_string(o) + "][" + std::to_string(i) + "]: " + m;
    }
    for (std::size_t i = 0; i < b.dogs[o].size(); ++i) {
      const std::string m = compare(a.dogs[o][i], b.dogs[o][i], abs);
      if (!m.empty()) return "D[" + std::to_string(o) + "][" + std::to_string(i) + "]: " + m;
    }
  }
  return "";
}

ScaleSpace run(Runtime& rt, const cv::Mat& src, const SiftScaleSpaceParams& p) {
  ScaleSpace s;
  sift_scale_space(rt, src, s, p);
  return s;
}

std::vector<cv::Mat> run(Runtime& rt, const cv::Mat& src, const MopsPyramidParams& p) {
  std::vector<cv::Mat> levels;
  mops_pyramid(rt, src, levels, p);
  return levels;
}

TEST(PyramidOpenCL, SiftParity) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const SiftScaleSpaceParams params[] = {sift(3, 0.5, true, 0), sift(2, 0.0, false, 0),
                                         sift(4, 0.8, false, 2)};
  for (const auto& s : parity_sizes())
    for (const auto& p : params)
      for (int type : {CV_8UC1, CV_32FC1}) {
        // Fresh memory is slow to fault in on the CI machine: upsample the small sizes only,
        // and 1280x720 once (u8, two octaves); more adds time, not coverage.
        if (p.upsample && s.width > 100) continue;
        if (s.width > 1000 && (p.octaves != 2 || type != CV_8UC1)) continue;
        SCOPED_TRACE(s.name() + " s=" + std::to_string(p.intervals) +
                     (p.upsample ? " upsampled" : "") + (type == CV_8UC1 ? " u8" : " f32"));
        cv::Mat src = random_image(s, type, 13, 0, 1);
        EXPECT_EQ(compare_space(run(*cl, src, p), run(fallback_runtime(), src, p), 1e-5), "");
      }
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(PyramidOpenCL, SiftRefillsTheSameScaleSpace) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  // Outputs are refilled in place when the layout fits, and reallocated when it does not
  // (another size, or images a fallback run left there).
  const SiftScaleSpaceParams p = sift(3, 0.5, false, 0);
  ScaleSpace s = run(fallback_runtime(), random_image({90, 70, false}, CV_8UC1, 1), p);
  for (unsigned seed : {2u, 3u}) {
    cv::Mat src = random_image({90, 70, false}, CV_8UC1, seed);
    sift_scale_space(*cl, src, s, p);
    EXPECT_EQ(compare_space(s, run(fallback_runtime(), src, p), 1e-5), "") << seed;
  }
  const uchar* kept = s.gaussians[0][0].data;
  cv::Mat src = random_image({90, 70, false}, CV_8UC1, 4);
  sift_scale_space(*cl, src, s, p);
  EXPECT_EQ(s.gaussians[0][0].data, kept);
  EXPECT_EQ(compare_space(s, run(fallback_runtime(), src, p), 1e-5), "");
  cv::Mat other = random_image({50, 40, false}, CV_8UC1, 5);
  sift_scale_space(*cl, other, s, p);
  EXPECT_EQ(compare_space(s, run(fallback_runtime(), other, p), 1e-5), "");
}

TEST(PyramidOpenCL, MopsParity) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const MopsPyramidParams params[] = {{}, {1.6, 8, 2}, {0.7, 3, 1}};
  for (const auto& s : parity_sizes())
    for (const auto& p : params)
      for (int type : {CV_8UC1, CV_32FC1}) {
        SCOPED_TRACE(s.name() + " sigma_p=" + std::to_string(p.sigma_p));
        cv::Mat src = random_image(s, type, 19, 0, 1);
        auto a = run(*cl, src, p), b = run(fallback_runtime(), src, p);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t l = 0; l < a.size(); ++l)
          EXPECT_EQ(testkit::float_mismatch(a[l], b[l], 1e-5, 1e-5), "") << "level " << l;
      }
}

TEST(PyramidFallback, SiftStructure) {
  Runtime& rt = fallback_runtime();
  cv::Mat src = random_image({100, 70, false}, CV_8UC1, 3);
  ScaleSpace s = run(rt, src, SiftScaleSpaceParams{});
  // 200x140 -> 100x70 -> 50x35 -> 25x18; 13x9 would be under 16 pixels.
  ASSERT_EQ(s.gaussians.size(), 4u);
  EXPECT_EQ(s.gaussians[0][0].size(), cv::Size(200, 140));
  EXPECT_EQ(s.gaussians[3][0].size(), cv::Size(25, 18));
  EXPECT_TRUE(s.upsampled);
  EXPECT_EQ(s.intervals, 3);
  EXPECT_EQ(s.sigma, 1.6);
  for (std::size_t o = 0; o < s.gaussians.size(); ++o) {
    ASSERT_EQ(s.gaussians[o].size(), 6u);
    ASSERT_EQ(s.dogs[o].size(), 5u);
    for (int i = 0; i < 5; ++i) {
      cv::Mat d = s.gaussians[o][i + 1] - s.gaussians[o][i];
      EXPECT_EQ(testkit::exact_mismatch(s.dogs[o][i], d), "");
    }
    if (o > 0) {  // the next octave's base is G[s] of the previous one, every second pixel
      const cv::Mat& prev = s.gaussians[o - 1][3];
      for (int y = 0; y < s.gaussians[o][0].rows; ++y)
        for (int x = 0; x < s.gaussians[o][0].cols; ++x)
          ASSERT_EQ(s.gaussians[o][0].at<float>(y, x), prev.at<float>(2 * y, 2 * x));
    }
  }
  EXPECT_EQ(run(rt, src, sift(3, 0.5, false, 2)).gaussians.size(), 2u);
  EXPECT_EQ(run(rt, cv::Mat(5, 7, CV_8UC1, cv::Scalar(1)), SiftScaleSpaceParams{}).gaussians.size(),
            1u);
  // A constant image stays constant (u8 scaled to [0, 1]) and its DoG is 0.
  ScaleSpace c = run(rt, cv::Mat(40, 50, CV_8UC1, cv::Scalar(51)), SiftScaleSpaceParams{});
  for (const auto& oct : c.gaussians)
    for (const auto& g : oct)
      EXPECT_EQ(testkit::float_mismatch(g, cv::Mat(g.size(), CV_32FC1, cv::Scalar(0.2)), 1e-6, 0),
                "");
  for (const auto& oct : c.dogs)
    for (const auto& d : oct) EXPECT_LE(cv::norm(d, cv::NORM_INF), 1e-6);
}

// Every second pixel, starting at 0: ceil(w / 2) x ceil(h / 2).
cv::Size halved(cv::Size s) {
  return {(s.width + 1) / 2, (s.height + 1) / 2};
}

cv::Mat decimated(const cv::Mat& m) {
  cv::Mat d(halved(m.size()), CV_32FC1);
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) d.at<float>(y, x) = m.at<float>(2 * y, 2 * x);
  return d;
}

// The same chain with OpenCV: convert, cv::resize (bilinear), cv::GaussianBlur with our
// kernel sides, decimation (a loop: cv::resize INTER_NEAREST does not take every second
// pixel of an odd size), cv::subtract.
ScaleSpace opencv_chain(const cv::Mat& src, const SiftScaleSpaceParams& p) {
  cv::Mat f;
  src.convertTo(f, CV_32F, src.depth() == CV_8U ? 1.0 / 255 : 1.0);
  if (p.upsample) cv::resize(f, f, cv::Size(), 2, 2, cv::INTER_LINEAR);
  auto blur = [](const cv::Mat& in, cv::Mat& out, double sigma) {
    const int k = gaussian_ksize(sigma);
    cv::GaussianBlur(in, out, cv::Size(k, k), sigma, sigma,
                     cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  };
  const double b = p.assumed_blur * (p.upsample ? 2 : 1), k = std::pow(2.0, 1.0 / p.intervals);
  ScaleSpace s;
  const int n = int(run(fallback_runtime(), src, p).gaussians.size());
  for (int o = 0; o < n; ++o) {
    std::vector<cv::Mat> g(p.intervals + 3), d(p.intervals + 2);
    if (o == 0) {
      blur(f, g[0], std::sqrt(p.sigma * p.sigma - b * b));
    } else {
      g[0] = decimated(s.gaussians[o - 1][p.intervals]);
    }
    for (int i = 1; i < p.intervals + 3; ++i) {
      blur(g[i - 1], g[i], p.sigma * std::pow(k, i - 1) * std::sqrt(k * k - 1));
      cv::subtract(g[i], g[i - 1], d[i - 1]);
    }
    s.gaussians.push_back(g);
    s.dogs.push_back(d);
  }
  return s;
}

void expect_sift_matches_opencv(Runtime& rt) {
  for (const auto& p : {sift(3, 0.5, true, 0), sift(2, 0.0, false, 0)})
    for (cv::Size size : {cv::Size(64, 48), cv::Size(97, 61)}) {
      SCOPED_TRACE(std::to_string(size.width) + (p.upsample ? " upsampled" : ""));
      cv::Mat src = testkit::scene_image(size, 9);
      EXPECT_EQ(compare_space(run(rt, src, p), opencv_chain(src, p), 1e-5), "");
    }
}

TEST(PyramidFallback, SiftMatchesOpenCVChain) {
  expect_sift_matches_opencv(fallback_runtime());
}

TEST(PyramidOpenCL, SiftMatchesOpenCVChain) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_sift_matches_opencv(*cl);
}

void expect_blob_scale(Runtime& rt) {
  // A Gaussian blob of std t: G(sigma) - G(k sigma) at its centre is largest where
  // sigma * sqrt(k) = t. Put t there for octave 1, DoG 1 (sigma = 1.6 * 2^(1/3) * 2 input px).
  const double k = std::pow(2.0, 1.0 / 3), sigma = 1.6 * k * 2, t = sigma * std::sqrt(k);
  cv::Mat img(128, 128, CV_32FC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<float>(y, x) =
          float(std::exp(-((x - 64) * (x - 64) + (y - 64) * (y - 64)) / (2 * t * t)));
  ScaleSpace s = run(rt, img, sift(3, 0.0, false, 0));
  double best = 0, best_sigma = 0;
  for (std::size_t o = 0; o < s.dogs.size(); ++o)
    for (std::size_t i = 0; i < s.dogs[o].size(); ++i) {
      const int c = 64 >> o;
      const float v = s.dogs[o][i].at<float>(c, c);
      if (v < best) {
        best = v;
        best_sigma = 1.6 * std::pow(k, double(i)) * double(1 << o);
      }
    }
  EXPECT_LT(best, 0.0);  // a bright blob is a DoG minimum
  EXPECT_NEAR(std::log2(best_sigma / sigma), 0.0, 1.0 / 6) << "found sigma " << best_sigma;
  // It is a minimum in space too, and against the neighbouring scales of octave 1.
  const cv::Mat& d = s.dogs[1][1];
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx || dy) {
        EXPECT_LT(d.at<float>(32, 32), d.at<float>(32 + dy, 32 + dx));
      }
  EXPECT_LT(d.at<float>(32, 32), s.dogs[1][0].at<float>(32, 32));
  EXPECT_LT(d.at<float>(32, 32), s.dogs[1][2].at<float>(32, 32));
}

TEST(PyramidFallback, DogOfBlobPeaksAtItsScale) {
  expect_blob_scale(fallback_runtime());
}

TEST(PyramidOpenCL, DogOfBlobPeaksAtItsScale) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_blob_scale(*cl);
}

void expect_mops_is_blur_then_subsample(Runtime& rt) {
  for (cv::Size size : {cv::Size(640, 480), cv::Size(75, 41)}) {
    cv::Mat src = testkit::scene_image(size, 4);
    MopsPyramidParams p;
    p.sigma_p = 1.0;
    p.levels = 4;
    p.min_size = 8;
    auto levels = run(rt, src, p);
    cv::Mat f;
    src.convertTo(f, CV_32F, 1.0 / 255);
    ASSERT_GE(levels.size(), 3u);
    EXPECT_EQ(testkit::float_mismatch(levels[0], f, 1e-6, 0), "");
    for (std::size_t l = 1; l < levels.size(); ++l) {
      SCOPED_TRACE(std::to_string(size.width) + " level " + std::to_string(l));
      ASSERT_EQ(levels[l].size(),
                cv::Size((levels[l - 1].cols + 1) / 2, (levels[l - 1].rows + 1) / 2));
      cv::Mat ours, ref;  // ours: gaussian_blur then subsample, exact; OpenCV within 1e-5
      gaussian_blur(rt, levels[l - 1], ours, {p.sigma_p});
      const int k = gaussian_ksize(p.sigma_p);
      cv::GaussianBlur(levels[l - 1], ref, cv::Size(k, k), p.sigma_p, p.sigma_p,
                       cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
      EXPECT_EQ(testkit::exact_mismatch(levels[l], decimated(ours)), "");
      EXPECT_EQ(testkit::float_mismatch(levels[l], decimated(ref), 1e-5, 1e-5), "");
    }
  }
}

TEST(PyramidFallback, MopsIsBlurThenSubsample) {
  Runtime& rt = fallback_runtime();
  expect_mops_is_blur_then_subsample(rt);
  // Level count: 640x480 -> 320x240 -> 160x120 -> 80x60 with min_size 32 and 4 levels;
  // min_size 100 stops after 160x120; a constant stays constant.
  cv::Mat c(480, 640, CV_32FC1, cv::Scalar(0.3));
  EXPECT_EQ(run(rt, c, MopsPyramidParams{}).size(), 4u);
  MopsPyramidParams deep;
  deep.levels = 8;
  deep.min_size = 100;
  auto few = run(rt, c, deep);
  ASSERT_EQ(few.size(), 3u);
  EXPECT_EQ(testkit::float_mismatch(few[2], cv::Mat(120, 160, CV_32FC1, cv::Scalar(0.3)), 1e-6, 0),
            "");
  EXPECT_EQ(run(rt, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), MopsPyramidParams{}).size(), 1u);
}

TEST(PyramidOpenCL, MopsIsBlurThenSubsample) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_mops_is_blur_then_subsample(*cl);
}

TEST(PyramidFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat ok(32, 32, CV_8UC1, cv::Scalar(1));
  auto sift_code = [&](const cv::Mat& src, const SiftScaleSpaceParams& p) {
    ScaleSpace s;
    try {
      sift_scale_space(rt, src, s, p);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("sift_scale_space"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  EXPECT_EQ(sift_code(cv::Mat(), {}), ErrorCode::InvalidArgument);
  EXPECT_EQ(sift_code(cv::Mat(8, 8, CV_16UC1), {}), ErrorCode::InvalidArgument);
  EXPECT_EQ(sift_code(ok, sift(0, 0.5, true, 0)), ErrorCode::InvalidArgument);
  EXPECT_EQ(sift_code(ok, sift(3, -0.5, true, 0)), ErrorCode::InvalidArgument);
  EXPECT_EQ(sift_code(ok, sift(3, 0.8, true, 0)), ErrorCode::InvalidArgument);  // 1.6 <= 2*0.8
  EXPECT_EQ(sift_code(ok, sift(3, 0.5, true, -1)), ErrorCode::InvalidArgument);
  SiftScaleSpaceParams bad_sigma;
  bad_sigma.sigma = 0;
  EXPECT_EQ(sift_code(ok, bad_sigma), ErrorCode::InvalidArgument);
  auto mops_code = [&](const cv::Mat& src, const MopsPyramidParams& p) {
    std::vector<cv::Mat> levels;
    try {
      mops_pyramid(rt, src, levels, p);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("mops_pyramid"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;
  };
  EXPECT_EQ(mops_code(cv::Mat(), {}), ErrorCode::InvalidArgument);
  EXPECT_EQ(mops_code(cv::Mat(8, 8, CV_32FC2), {}), ErrorCode::InvalidArgument);
  EXPECT_EQ(mops_code(ok, {0.0, 4, 32}), ErrorCode::InvalidArgument);
  EXPECT_EQ(mops_code(ok, {1.0, 0, 32}), ErrorCode::InvalidArgument);
  EXPECT_EQ(mops_code(ok, {1.0, 4, 0}), ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace uav
