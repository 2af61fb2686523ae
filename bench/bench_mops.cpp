// mops/{opencl,fallback}/{320x240,640x480,752x480}: detect_mops with default parameters on the
// scene image (4 levels, 500 points per level, descriptors). No opencv variant: OpenCV has no
// MOPS, and ORB or goodFeaturesToTrack + a descriptor is not the same work.
#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/mops.hpp"

namespace uav::bench {
namespace {

const bool registered = [] {
  register_op("mops",
              [](cv::Size size, Runtime* rt) -> Step {
                auto img = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
                return [img, rt] { benchmark::DoNotOptimize(detect_mops(*rt, *img)); };
              },
              {"opencl", "fallback"});
  return true;
}();

}  // namespace
}  // namespace uav::bench
