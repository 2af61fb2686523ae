// box_filter/{opencl,fallback,opencv}/{320x240,640x480,752x480}: u8, 5x5 (the stereo band
// mask's mean filter), border replicate; OpenCV: cv::boxFilter with the same parameters.
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/box_filter.hpp"

namespace uav::bench {
namespace {

constexpr int kK = 5;

const bool registered = [] {
  register_op("box_filter", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
    auto dst = std::make_shared<cv::Mat>();
    if (!rt)
      return [src, dst] {
        cv::boxFilter(*src, *dst, -1, cv::Size(kK, kK), cv::Point(-1, -1), true,
                      cv::BORDER_REPLICATE);
      };
    return [src, dst, rt] { box_filter(*rt, *src, *dst, BoxFilterParams{kK}); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
