// remap/{opencl,fallback,opencv}/{320x240,640x480,752x480}: u8 image through a rectification
// map (cv::initUndistortRectifyMap of a made-up camera, CV_32FC1). OpenCV: cv::remap,
// INTER_LINEAR, BORDER_CONSTANT 0.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/remap.hpp"

namespace uav::bench {
namespace {

const bool registered = [] {
  register_op("remap", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
    auto mx = std::make_shared<cv::Mat>(), my = std::make_shared<cv::Mat>();
    const double f = 0.9 * size.width;
    const cv::Matx33d k(f, 0, size.width / 2.0, 0, f, size.height / 2.0, 0, 0, 1);
    const cv::Matx<double, 1, 5> dist(-0.28, 0.09, 0.001, -0.0007, 0);
    cv::Matx33d r;
    cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), r);
    cv::initUndistortRectifyMap(k, dist, r, k, size, CV_32FC1, *mx, *my);
    auto dst = std::make_shared<cv::Mat>();
    if (!rt)
      return [src, mx, my, dst] {
        cv::remap(*src, *dst, *mx, *my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      };
    return [src, mx, my, dst, rt] { remap_bilinear(*rt, *src, *mx, *my, *dst); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
