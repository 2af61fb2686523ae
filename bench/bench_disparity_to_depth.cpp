// disparity_to_depth/{opencl,fallback,opencv}/{320x240,640x480,752x480}: x16 disparities of a
// synthetic scene (with invalid pixels) to metres; OpenCV: convertTo (d / 16), divide (f B / d)
// and a masked copy of the valid pixels.
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/synthetic_depth.hpp"
#include "uav/depth.hpp"

namespace uav::bench {
namespace {

const DepthParams kParams = [] {
  DepthParams p;
  p.focal_px = 435.0f;
  p.baseline_m = 0.11f;
  return p;
}();

const bool registered = [] {
  register_op("disparity_to_depth", [](cv::Size size, Runtime* rt) -> Step {
    const cv::Mat z = testkit::synthetic_depth({size.width, size.height, false}, 1);
    auto disp = std::make_shared<cv::Mat>(z.size(), CV_16SC1);
    for (int y = 0; y < z.rows; ++y)
      for (int x = 0; x < z.cols; ++x) {
        const float v = z.at<float>(y, x);
        disp->at<short>(y, x) =
            v > 0 ? cv::saturate_cast<short>(16.0f * kParams.focal_px * kParams.baseline_m / v)
                  : short((kParams.min_disparity - 1) * 16);
      }
    auto depth = std::make_shared<cv::Mat>();
    if (!rt) {
      auto tmp = std::make_shared<cv::Mat>();
      return [disp, depth, tmp] {
        disp->convertTo(*tmp, CV_32F, 1.0 / 16.0);
        cv::divide(double(kParams.focal_px * kParams.baseline_m), *tmp, *tmp);
        depth->create(disp->size(), CV_32FC1);
        depth->setTo(0);
        tmp->copyTo(*depth, *disp > (kParams.min_disparity - 1) * 16);
      };
    }
    return [disp, depth, rt] { disparity_to_depth(*rt, *disp, *depth, kParams); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
