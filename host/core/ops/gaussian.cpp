// gaussian_blur entry point (validate -> OpenCL launcher -> fallback) and the kernel weights.
#include "uav/gaussian.hpp"

#include <cmath>

#include "fallback/gaussian.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

namespace {
constexpr double kMaxSigma = 100;
constexpr int kMaxKsize = 1023;
}  // namespace

int gaussian_ksize(double sigma) {
  ops::require_range("gaussian_ksize", "sigma", sigma, 1e-9, kMaxSigma);
  return 2 * int(std::ceil(4 * sigma)) + 1;
}

std::vector<float> gaussian_kernel(double sigma, int ksize) {
  constexpr const char* op = "gaussian_kernel";
  ops::require_range(op, "sigma", sigma, 1e-9, kMaxSigma);
  if (ksize != 0) {
    ops::require_range(op, "ksize", ksize, 1, kMaxKsize);
    ops::require_odd(op, "ksize", ksize);
  }
  const int k = ksize == 0 ? gaussian_ksize(sigma) : ksize, r = (k - 1) / 2;
  std::vector<double> g(k);
  double sum = 0;
  for (int j = 0; j < k; ++j) {
    const double d = j - r;
    g[j] = std::exp(-d * d / (2 * sigma * sigma));
    sum += g[j];
  }
  std::vector<float> w(k);
  for (int j = 0; j < k; ++j) w[j] = float(g[j] / sum);
  return w;
}

void gaussian_blur(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const GaussianParams& p) {
  constexpr const char* op = "gaussian_blur";
  ops::require_image(op, "src", src, {CV_32FC1});
  ops::require_range(op, "sigma", p.sigma, 1e-9, kMaxSigma);
  if (p.ksize != 0) {
    ops::require_range(op, "ksize", p.ksize, 1, kMaxKsize);
    ops::require_odd(op, "ksize", p.ksize);
  }
  ops::prepare_output(op, src, dst, src.rows, src.cols, CV_32FC1);
  ops::run_op(
      rt, op,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::gaussian_blur(rt, src, dst, p);
#else
        return false;
#endif
      },
      [&] {
        const std::vector<float> full = gaussian_kernel(p.sigma, p.ksize);
        fallback::gaussian_blur(src, dst, {full.begin() + full.size() / 2, full.end()}, p.border);
      });
}

}  // namespace uav
