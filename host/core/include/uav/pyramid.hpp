// Image pyramids: the SIFT Gaussian / difference-of-Gaussian scale space and the MOPS pyramid.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/runtime.hpp"

namespace uav {

/// SIFT scale-space parameters (Lowe 2004).
struct SiftScaleSpaceParams {
  int intervals = 3;          ///< s: scales per octave, 1..10
  double sigma = 1.6;         ///< blur of each octave's base image, in that octave's pixels
  double assumed_blur = 0.5;  ///< blur already in the input, in input pixels, >= 0
  bool upsample = true;       ///< start from the input doubled in size (octave -1 of Lowe)
  int octaves = 0;            ///< 1..16; 0: octave 0 and then every octave whose smaller side
                              ///< is still >= 16 pixels
};

/// The scale space. Octave o's images are (w_0 / 2^o) x (h_0 / 2^o) (rounded up at each
/// halving), w_0 x h_0 = the input size, doubled when `upsampled`.
struct ScaleSpace {
  /// gaussians[o][i], i = 0..s+2: CV_32FC1, blur sigma * k^i (k = 2^(1/s)) in octave pixels.
  std::vector<std::vector<cv::Mat>> gaussians;
  /// dogs[o][i] = gaussians[o][i+1] - gaussians[o][i], i = 0..s+1.
  std::vector<std::vector<cv::Mat>> dogs;
  double sigma = 0;   ///< the base blur (SiftScaleSpaceParams::sigma)
  int intervals = 0;  ///< s
  /// Octave 0 is the input doubled; then an octave-o pixel spans 2^(o-1) input pixels
  /// (2^o otherwise), and G[o][i]'s blur in input pixels is sigma k^i 2^(o-1) (or 2^o).
  bool upsampled = false;
};

/// SIFT's Gaussian and DoG scale space of a CV_8UC1 (scaled by 1/255 to [0, 1]) or CV_32FC1
/// (used as it is) image:
///   1. base: the input, doubled by bilinear interpolation when p.upsample (pixel centres
///      aligned: output x samples input (x + 0.5) / 2 - 0.5, i.e. weights 3/4, 1/4 of the two
///      nearest input pixels, replicate border; as cv::resize INTER_LINEAR), then blurred from
///      the assumed blur b = assumed_blur (2 * assumed_blur when doubled) to sigma:
///      G[0] = gaussian_blur(base, sqrt(sigma^2 - b^2));
///   2. G[i] = gaussian_blur(G[i-1], sigma_i), sigma_i = sigma k^(i-1) sqrt(k^2 - 1), i = 1..s+2,
///      so G[i] has blur sigma k^i;
///   3. the next octave's G[0] = G[s] (blur 2 sigma) taken at every second pixel (x, y even);
///   4. D[i] = G[i+1] - G[i].
/// Every blur is uav::gaussian_blur with its default kernel side (gaussian_ksize) and border
/// replicate. Single precision, same order of arithmetic on both backends (within 1e-5).
/// Throws Error{InvalidArgument} for an empty image, another type, or a parameter out of range
/// (sigma must exceed the assumed blur b).
void sift_scale_space(Runtime& rt, const cv::Mat& src, ScaleSpace& out,
                      const SiftScaleSpaceParams& p);

/// MOPS pyramid parameters (Brown, Szeliski & Winder 2005).
struct MopsPyramidParams {
  double sigma_p = 1.0;  ///< blur before each subsampling, in that level's pixels, (0, 100]
  int levels = 4;        ///< at most this many levels, 1..16
  int min_size = 32;     ///< a level is added only while its smaller side is >= min_size (>= 1)
};

/// MOPS pyramid of a CV_8UC1 (scaled by 1/255 to [0, 1]) or CV_32FC1 image, CV_32FC1 levels:
///   level 0 = src as f32;
///   level l+1 = gaussian_blur(level l, sigma_p, border replicate) at every second pixel
///   (x, y even; size ceil(w/2) x ceil(h/2)).
/// Only the kept pixels are computed, with the same arithmetic as the full blur. `levels` is
/// cleared and refilled. Throws Error{InvalidArgument} for an empty image, another type, or a
/// parameter out of range.
void mops_pyramid(Runtime& rt, const cv::Mat& src, std::vector<cv::Mat>& levels,
                  const MopsPyramidParams& p);

}  // namespace uav
