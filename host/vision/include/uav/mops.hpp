// MOPS: multi-scale oriented patches (Brown, Szeliski & Winder 2005).
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/keypoint.hpp"
#include "uav/runtime.hpp"

namespace uav {

/// MOPS parameters (the paper's values by default).
struct MopsParams {
  int levels = 4;            ///< pyramid levels, 1..16 (fewer when the image gets small)
  double sigma_p = 1.0;      ///< pyramid blur before each subsampling by 2, level pixels
  double sigma_d = 1.0;      ///< Harris derivative scale, level pixels
  double sigma_i = 1.5;      ///< Harris integration scale, level pixels
  double sigma_o = 4.5;      ///< blur of the gradient that gives the orientation, level pixels
  float threshold = 10.0f;   ///< minimum harmonic-mean strength, on a 0..255 grey scale
  int keep_per_level = 500;  ///< points kept per level by ANMS, >= 0
  /// Per-level budget: level l keeps keep_by_level[l] points (>= 0) where given, else
  /// keep_per_level.
  std::vector<int> keep_by_level;
  double c_robust = 0.9;  ///< ANMS robustness: suppressed only by points f_j > f_i / c
};

/// Number of floats in a MOPS descriptor: 8 x 8 samples.
constexpr int kMopsDescriptorSize = 64;
/// Spacing of the descriptor samples, level pixels (an 8 x 8 grid covers 40 x 40 pixels).
constexpr double kMopsSampleSpacing = 5.0;

/// Detects MOPS features in `image` (CV_8UC1 grey, any stride): N x 64 CV_32F descriptors.
///
/// Per level l of mops_pyramid (P_0 = the image, P_{l+1} = P_l blurred by sigma_p and taken
/// at even pixels, so level-l pixel x is level-0 pixel 2^l x):
/// * strength: harris_response HarmonicMean f = det(H) / tr(H) of the structure tensor
///   (sigma_d, sigma_i; border replicate), reported on the 0..255 grey scale;
/// * corners: harris_nms 3 x 3 maxima with f > threshold, at least 1 px inside the level;
/// * ANMS (uav::anms, c_robust): the level's budget (keep_by_level[l], else keep_per_level) of
///   points of largest suppression radius;
/// * sub-pixel position: the maximum of the 2-D quadratic through the 3 x 3 strengths,
///   x^ = -H^-1 g (central differences); kept at the pixel when H is not negative definite
///   or |x^| > 1 in either coordinate;
/// * orientation theta = atan2(gy, gx) of the gradient of P_l blurred by sigma_o at x^:
///   the central-difference gradient weighted by a Gaussian of sigma_o centred on x^ over
///   +-ceil(4 sigma_o) px (the blur evaluated only at the points; border replicate; 0 where
///   the gradient vanishes);
/// * descriptor: 8 x 8 samples spaced 5 px on axes rotated by theta (sample (r, c) at offset
///   R(theta) (5 (c - 3.5), 5 (r - 3.5)), row-major), bilinear from P_l blurred by
///   sqrt(5) sigma_p, the blur level l + 2 has relative to level l (the paper samples two
///   levels up to avoid aliasing; this keeps the top levels usable), border replicate; then
///   d = (d - mean) / sd (population sd). Points whose patch is flat (sd < 1e-6 of the grey
///   range) are dropped.
/// Keypoints: x, y in level-0 pixels, size = 40 * 2^l, angle = theta in degrees [0, 360)
/// (y down), response = f, octave = l. Ordered by level, then by ANMS rank (largest radius
/// first). The image steps are ops (mops_pyramid, harris_response, harris_nms, gaussian_blur)
/// on the runtime's backend, the per-point steps run on the host: the OpenCL and fallback
/// backends differ only through the ops' float rounding. Scratch images are pooled and reused
/// by later calls (about 24 bytes per input pixel); concurrent calls are safe.
/// Throws Error{InvalidArgument} for an empty or non-CV_8UC1 image or parameters out of range.
Features detect_mops(Runtime& rt, const cv::Mat& image, const MopsParams& p = {});

}  // namespace uav
