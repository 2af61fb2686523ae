// sift/{opencl,fallback,opencv}/{320x240,640x480,752x480}: detect_sift with default
// parameters (upsampling on) on the scene image, keypoints and descriptors; OpenCV:
// cv::SIFT::detectAndCompute with its defaults (the same method and parameters).
// sift_noupsample/{opencl,fallback}/...: ours without the initial doubling (cv::SIFT has no
// such switch).
#include <opencv2/features2d.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/sift.hpp"

namespace uav::bench {
namespace {

const bool registered = [] {
  register_op("sift", [](cv::Size size, Runtime* rt) -> Step {
    auto img = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
    if (!rt) {
      auto sift = cv::SIFT::create();
      auto kp = std::make_shared<std::vector<cv::KeyPoint>>();
      auto desc = std::make_shared<cv::Mat>();
      return [img, sift, kp, desc] { sift->detectAndCompute(*img, cv::noArray(), *kp, *desc); };
    }
    return [img, rt] { benchmark::DoNotOptimize(detect_sift(*rt, *img)); };
  });
  register_op("sift_noupsample",
              [](cv::Size size, Runtime* rt) -> Step {
                auto img = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
                SiftParams p;
                p.upsample = false;
                return [img, rt, p] { benchmark::DoNotOptimize(detect_sift(*rt, *img, p)); };
              },
              {"opencl", "fallback"});
  return true;
}();

}  // namespace
}  // namespace uav::bench
