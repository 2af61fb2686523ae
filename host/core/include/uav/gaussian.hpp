// Separable Gaussian blur of float images, and the Gaussian kernel it uses.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/border.hpp"
#include "uav/runtime.hpp"

namespace uav {

/// Gaussian blur parameters.
struct GaussianParams {
  double sigma = 1.0;  ///< standard deviation in pixels, 0 < sigma <= 100
  int ksize = 0;       ///< odd kernel side 1..1023; 0: gaussian_ksize(sigma) = 2*ceil(4*sigma)+1
  Border border = Border::Replicate;
};

/// The default kernel side for `sigma`: 2 * ceil(4 * sigma) + 1 (covers +-4 sigma).
/// Throws Error{InvalidArgument} unless 0 < sigma <= 100.
int gaussian_ksize(double sigma);

/// The normalised 1-D Gaussian kernel of side k (k = gaussian_ksize(sigma) when ksize is 0):
///
///   w_j = g_j / sum_i g_i,  g_j = exp(-(j - r)^2 / (2 sigma^2)),  j = 0..k-1,  r = (k - 1) / 2
///
/// evaluated and normalised in double, then rounded once to float. This is how
/// cv::getGaussianKernel(k, sigma, CV_32F) builds its kernel for sigma > 0 (checked bit-exact
/// by the tests). The kernel is exactly symmetric: w_{r-i} = w_{r+i}.
/// Throws Error{InvalidArgument} for sigma outside (0, 100] or an even / out-of-range ksize.
std::vector<float> gaussian_kernel(double sigma, int ksize = 0);

/// Gaussian blur of a CV_32FC1 image with w = gaussian_kernel(p.sigma, p.ksize), separable:
/// first along rows, then along columns, each with the kernel folded about its centre,
///
///   t(x, y)   = w_r * s(x, y)   + sum_{i=1..r} w_{r+i} * (s(x-i, y) + s(x+i, y))
///   dst(x, y) = w_r * t(x, y)   + sum_{i=1..r} w_{r+i} * (t(x, y-i) + t(x, y+i))
///
/// summed in that order (i ascending) in single precision on both backends; coordinates
/// outside the image follow p.border. Within 1e-5 relative of
/// cv::GaussianBlur(src, dst, Size(k, k), sigma, sigma, border | BORDER_ISOLATED).
/// An ROI is filtered as an image of its own. `dst` is (re)allocated to src's size (CV_32FC1);
/// it must not alias `src`.
/// Throws Error{InvalidArgument} for an empty image, another type, or bad sigma / ksize.
void gaussian_blur(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const GaussianParams& p);

}  // namespace uav
