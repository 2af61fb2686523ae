// harris_response/{opencl,fallback,opencv,opencv_ocl}/{320x240,640x480,752x480}: f32 scene in
// [0, 1), OpenCV mode (3x3 Sobel, block 2, k 0.04, reflect-101) against cv::cornerHarris with
// the same parameters, the like-for-like comparison (on cv::UMat for opencv_ocl);
// harris_response_mops/{opencl,fallback}: the HarmonicMean mode MOPS uses (sigma_d 1, sigma_i
// 1.5), which does more work (two Gaussian stages), for reference.
#include <opencv2/imgproc.hpp>

#include "bench_opencv_ocl.hpp"
#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/harris.hpp"

namespace uav::bench {
namespace {

constexpr int kBlock = 2;
constexpr double kK = 0.04;

cv::Mat input(cv::Size size) {
  cv::Mat f;
  testkit::scene_image(size, 1).convertTo(f, CV_32F, 1.0 / 255);
  return f;
}

HarrisParams opencv_mode() {
  HarrisParams p;
  p.mode = HarrisMode::OpenCV;
  p.block_size = kBlock;
  p.k = kK;
  return p;
}

const bool registered = [] {
  register_op("harris_response", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(input(size));
    auto dst = std::make_shared<cv::Mat>();
    if (!rt)
      return [src, dst] { cv::cornerHarris(*src, *dst, kBlock, 3, kK, cv::BORDER_REFLECT_101); };
    return [src, dst, rt] { harris_response(*rt, *src, *dst, opencv_mode()); };
  });
  register_opencv_ocl("harris_response", [](cv::Size size) -> Step {
    auto src = std::make_shared<cv::UMat>(input(size).getUMat(cv::ACCESS_READ).clone());
    auto dst = std::make_shared<cv::UMat>();
    return [src, dst] { cv::cornerHarris(*src, *dst, kBlock, 3, kK, cv::BORDER_REFLECT_101); };
  });
  register_op("harris_response_mops",
              [](cv::Size size, Runtime* rt) -> Step {
                auto src = std::make_shared<cv::Mat>(input(size));
                auto dst = std::make_shared<cv::Mat>();
                return [src, dst, rt] { harris_response(*rt, *src, *dst, HarrisParams{}); };
              },
              {"opencl", "fallback"});
  return true;
}();

}  // namespace
}  // namespace uav::bench
