// SIFT keypoints and descriptors (Lowe 2004) on the sift_scale_space pyramid.
#pragma once
#include <opencv2/core.hpp>

#include "uav/keypoint.hpp"
#include "uav/runtime.hpp"

namespace uav {

/// SIFT parameters (Lowe's values by default; the same meaning as cv::SIFT's).
struct SiftParams {
  int intervals = 3;                 ///< s: DoG intervals per octave, 1..8
  double sigma = 1.6;                ///< blur of each octave's first Gaussian level (octave pixels)
  double contrast_threshold = 0.04;  ///< |D(x^)| >= contrast_threshold / s, on images in [0, 1]
  double edge_threshold = 10;        ///< r: keep tr(H)^2 / det(H) < (r + 1)^2 / r, r >= 1
  bool upsample = true;              ///< double the image first (input blur assumed 0.5 px)
  int max_features = 0;              ///< 0 = all; else keep the strongest (by response)
  /// How a budget (max_features > 0) is spread. 0: the strongest overall. G > 0: by octave and
  /// over the image: each octave is cut into G x G cells, and the candidates are taken in
  /// rounds, round r holding the r-th strongest of every (octave, cell), strongest first within
  /// a round, until the budget is filled (so weak-texture regions and every octave keep some).
  int budget_grid = 0;
};

/// Number of floats in a SIFT descriptor: 4 x 4 spatial cells x 8 orientations.
constexpr int kSiftDescriptorSize = 128;

/// Detects SIFT keypoints in `image` (CV_8UC1 grey, any stride) and computes their
/// descriptors (N x 128 CV_32F).
///
/// Scale space: sift_scale_space (include/uav/pyramid.hpp) on the image scaled to [0, 1],
/// octave o holds Gaussians L(x, y, sigma 2^(i/s)), i = 0..s+2, and D_i = L_{i+1} - L_i.
///
/// Detection, per octave and DoG level i = 1..s, on pixels at least 5 px from the border:
/// * candidates: |D| > 0.5 * contrast_threshold / s and D >= (or <=) all 26 neighbours in
///   3 x 3 x 3 (x, y, i);
/// * refinement (up to 5 iterations): the 3-D quadratic Taylor fit with central differences
///   g = dD/dv, H = d2D/dv2 (v = x, y, i); v^ = -H^-1 g; while some |v^_k| > 0.5 the sample
///   moves to the rounded neighbour; rejected if H is singular, the point leaves the octave
///   (border or level range) or it has not converged after 5 steps;
/// * contrast: |D(v^)| = |D + g.v^ / 2| >= contrast_threshold / s (response = that value);
/// * edges: with the 2 x 2 spatial Hessian, det > 0 and tr^2 / det < (r + 1)^2 / r.
/// Keypoint scale sigma_k = sigma 2^((i + v^_i) / s) octave pixels; size = 2 sigma_k in
/// input pixels (the diameter, like cv::KeyPoint).
///
/// Orientation: gradients m = |grad L|, theta = atan2(dy, dx) by central differences on the
/// Gaussian level nearest the keypoint's scale; a 36-bin histogram over a circular window of
/// radius 3 * 1.5 sigma_k, each sample weighted by m and a Gaussian of sigma 1.5 sigma_k and
/// split linearly between its two nearest bins; smoothed twice with (1 2 1) / 4 (circular);
/// every local peak >= 0.8 x the highest gives a keypoint, its angle refined by a parabola
/// through the peak and its neighbours.
///
/// Descriptor: a 4 x 4 grid of cells of side 3 sigma_k, rotated to the keypoint's angle, over a
/// window of radius 3 sigma_k sqrt(2) (4 + 1) / 2; each sample's gradient (angle relative to
/// the keypoint's) goes to 8 orientation bins with trilinear weights in (row, column,
/// orientation), weighted by m and by a Gaussian of sigma = 2 cells (half the window width).
/// The 128 values are normalised to unit length, clipped at 0.2, renormalised and scaled by
/// 512 (OpenCV's scale: L2 distances are comparable to cv::SIFT's; kept as float).
///
/// Output: keypoints sorted by response (descending), ties by (x, y, size, angle); octave is
/// -1 for the doubled octave when upsampling; angle as atan2(gy, gx) with y down, degrees.
/// Positions: pixel (x, y) of ScaleSpace octave o (= Keypoint::octave, + 1 when doubled) is
/// input pixel (x 2^o, y 2^o), or with the doubling
/// ((x 2^o - 0.5) / 2, (y 2^o - 0.5) / 2) (sift_scale_space's centre-aligned upsampling).
///
/// Backends: the scale space runs on the runtime's backend (OpenCL or fallback); everything
/// after it runs on the host, so the two differ only through the scale space's float rounding.
/// The host work (gradient images, extrema, orientations, descriptors) runs on std::threads
/// over levels, row bands and keypoint chunks; the result does not depend on the thread
/// count. Scratch images (the scale space, the gradient images) are kept in a small pool and
/// reused by later calls of any thread (about 360 bytes per input pixel with the doubling,
/// 110 MB at 640 x 480; 90 bytes without).
/// Thread-safe: concurrent calls take separate scratch sets.
/// Throws Error{InvalidArgument} for an empty or non-CV_8UC1 image or parameters out of range.
Features detect_sift(Runtime& rt, const cv::Mat& image, const SiftParams& p = {});

}  // namespace uav
