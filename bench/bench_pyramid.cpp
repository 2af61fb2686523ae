// sift_scale_space/{opencl,fallback,opencv}/{320x240,640x480,752x480}: u8 scene, Lowe's
// defaults (s = 3, sigma 1.6, assumed blur 0.5, 2x upsample, octaves down to 16 px), Gaussian
// and DoG images read back; OpenCV: the same chain with cv::resize (bilinear up), a
// decimation loop, cv::GaussianBlur with the same kernel sides and cv::subtract.
// mops_pyramid/{opencl,fallback,opencv}: 4 levels, sigma_p 1; OpenCV: GaussianBlur + decimation.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/gaussian.hpp"
#include "uav/pyramid.hpp"

namespace uav::bench {
namespace {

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

void blur(const cv::Mat& in, cv::Mat& out, double sigma) {
  const int k = gaussian_ksize(sigma);
  cv::GaussianBlur(in, out, cv::Size(k, k), sigma, sigma, cv::BORDER_REPLICATE);
}

// Lowe's chain with OpenCV, into `s` (the same octave count as ours).
void opencv_sift(const cv::Mat& src, ScaleSpace& s) {
  const int intervals = 3;
  const double sigma = 1.6, k = std::pow(2.0, 1.0 / intervals);
  cv::Mat f;
  src.convertTo(f, CV_32F, 1.0 / 255);
  cv::resize(f, f, cv::Size(), 2, 2, cv::INTER_LINEAR);
  int n = 1;
  for (cv::Size z = halved(f.size()); std::min(z.width, z.height) >= 16; ++n) z = halved(z);
  s.gaussians.resize(n);
  s.dogs.resize(n);
  for (int o = 0; o < n; ++o) {
    auto& g = s.gaussians[o];
    auto& d = s.dogs[o];
    g.resize(intervals + 3);
    d.resize(intervals + 2);
    if (o == 0)
      blur(f, g[0], std::sqrt(sigma * sigma - 1.0));
    else
      g[0] = decimated(s.gaussians[o - 1][intervals]);
    for (int i = 1; i < intervals + 3; ++i) {
      blur(g[i - 1], g[i], sigma * std::pow(k, i - 1) * std::sqrt(k * k - 1));
      cv::subtract(g[i], g[i - 1], d[i - 1]);
    }
  }
}

const bool registered = [] {
  register_op("sift_scale_space", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
    auto out = std::make_shared<ScaleSpace>();
    if (!rt) return [src, out] { opencv_sift(*src, *out); };
    return [src, out, rt] { sift_scale_space(*rt, *src, *out, SiftScaleSpaceParams{}); };
  });
  register_op("mops_pyramid", [](cv::Size size, Runtime* rt) -> Step {
    auto src = std::make_shared<cv::Mat>(testkit::scene_image(size, 1));
    auto out = std::make_shared<std::vector<cv::Mat>>(4);
    if (!rt)
      return [src, out] {
        auto& l = *out;
        src->convertTo(l[0], CV_32F, 1.0 / 255);
        cv::Mat b;
        for (int i = 1; i < 4; ++i) {
          blur(l[i - 1], b, 1.0);
          l[i] = decimated(b);
        }
      };
    return [src, out, rt] { mops_pyramid(*rt, *src, *out, MopsPyramidParams{}); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
