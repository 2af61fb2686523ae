// threshold/{opencl,fallback,opencv}/{320x240,640x480,752x480}: u8 Binary at 127.5 (keeps
// 128..255) to 255; OpenCV: cv::threshold THRESH_BINARY at the same level.
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/threshold.hpp"

namespace uav::bench {
namespace {

const bool registered = [] {
  register_op("threshold", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
    auto dst = std::make_shared<cv::Mat>();
    if (!rt) return [src, dst] { cv::threshold(*src, *dst, 127.5, 255, cv::THRESH_BINARY); };
    ThresholdParams p;
    p.thresh = 127.5f;
    return [src, dst, rt, p] { threshold(*rt, *src, *dst, p); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
