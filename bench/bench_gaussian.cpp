// gaussian_blur/{opencl,fallback,opencv,opencv_ocl}/{320x240,640x480,752x480}: f32 in [0, 1),
// sigma 1.6 with the default kernel (2*ceil(4*1.6)+1 = 15), border replicate; OpenCV:
// cv::GaussianBlur with the same kernel size and sigma (on cv::UMat for opencv_ocl).
#include <opencv2/imgproc.hpp>

#include "bench_opencv_ocl.hpp"
#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/gaussian.hpp"

namespace uav::bench {
namespace {

constexpr double kSigma = 1.6;

cv::Mat input(cv::Size size) {
  cv::Mat f;
  testkit::scene_image(size, 1).convertTo(f, CV_32F, 1.0 / 255);
  return f;
}

const bool registered = [] {
  const int k = gaussian_ksize(kSigma);
  register_op("gaussian_blur", [k](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(input(size));
    auto dst = std::make_shared<cv::Mat>();
    if (!rt)
      return [src, dst, k] {
        cv::GaussianBlur(*src, *dst, cv::Size(k, k), kSigma, kSigma, cv::BORDER_REPLICATE);
      };
    return [src, dst, rt] { gaussian_blur(*rt, *src, *dst, GaussianParams{kSigma}); };
  });
  register_opencv_ocl("gaussian_blur", [k](cv::Size size) -> Step {
    auto src = std::make_shared<cv::UMat>(input(size).getUMat(cv::ACCESS_READ).clone());
    auto dst = std::make_shared<cv::UMat>();
    return [src, dst, k] {
      cv::GaussianBlur(*src, *dst, cv::Size(k, k), kSigma, kSigma, cv::BORDER_REPLICATE);
    };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
