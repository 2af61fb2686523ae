// morphology/{opencl,fallback,opencv}/{320x240,640x480,752x480}: erode 3 x 3 of a binary mask
// (the band mask's cleaning); OpenCV: cv::erode with the same rectangle and default border.
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/morphology.hpp"

namespace uav::bench {
namespace {

constexpr int kK = 3;

const bool registered = [] {
  register_op("morphology", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(testkit::scene_image(size, 1) > 128);
    auto dst = std::make_shared<cv::Mat>();
    if (!rt) {
      const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kK, kK));
      return [src, dst, kernel] { cv::erode(*src, *dst, kernel); };
    }
    MorphParams erode;
    erode.op = MorphOp::Erode;
    erode.ksize = kK;
    return [src, dst, rt, erode] { morphology(*rt, *src, *dst, erode); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
