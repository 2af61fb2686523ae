// SAD block-matching stereo (DJI Guidance / cv::StereoBM family) on a rectified pair.
#pragma once
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// Block-matching parameters. Disparities are in pixels of the left (reference) image.
struct SadParams {
  int num_disparities = 64;    ///< D: disparities searched, 1..256 (any value, not only x16)
  int min_disparity = 0;       ///< m: smallest disparity searched, -1024..1024
  int block_size = 9;          ///< k: odd window side, 3..31
  int prefilter_cap = 31;      ///< c: x-Sobel clip, 1..63; 0 = match raw intensities
  int texture_threshold = 10;  ///< t: minimum window texture (see below), 0..2^24; 0 = off
  int uniqueness_ratio = 15;   ///< u: percent margin of the best cost, 0..100; 0 = no check
  int lr_max_diff = 1;         ///< largest left-right disparity difference, 0..255; < 0: no check
  bool subpixel = true;        ///< parabola fit on the costs (else integer disparities x16)
};

/// Dense disparity of a rectified pair by sum-of-absolute-differences block matching.
///
/// For a left pixel (x, y) with disparity d the matching right pixel is (x - d, y).
/// W x H image, D = num_disparities, m = min_disparity, r = (block_size - 1) / 2.
///
/// 1. Prefilter (each image). S(x, y) = sum_{j=-1..1} w_j (I(x+1, y+j) - I(x-1, y+j)),
///    w = (1, 2, 1), coordinates clamped to the image (replicate border).
///    c > 0: F = clamp(S, -c, c) + c (in 0..2c), as StereoBM's XSOBEL prefilter; c = 0: F = I.
///    Texture gradient of the left image: G = |clamp(S, -c', c')|, c' = c if c > 0 else 63.
/// 2. Valid region: rows r <= y <= H-1-r and columns xlo <= x <= xhi with
///    xlo = r + max(0, m + D - 1), xhi = W - 1 - r + min(0, m): exactly the pixels whose
///    window, and whose window shifted by every searched d, lie inside both images.
///    Every other pixel is invalid (an image too small for any such pixel is all invalid).
/// 3. Cost: C(x, y, d) = sum_{|i|, |j| <= r} |FL(x+i, y+j) - FR(x+i-d, y+j)|, integer,
///    for d = m .. m+D-1.
/// 4. Winner-take-all: d* = argmin_d C(x, y, d), ties to the smallest d; C* = C(x, y, d*).
/// 5. Uniqueness (u > 0): C2 = min C(x, y, d) over |d - d*| >= 2 (none when no such d);
///    invalid when 100 * C2 <= (100 + u) * C* (the same rule as StereoBM's).
/// 6. Texture (t > 0): invalid when sum_{|i|, |j| <= r} G(x+i, y+j) < t.
/// 7. Left-right check (lr_max_diff >= 0): the right view's disparity of right pixel xr is
///    dR(xr) = argmin C(xr + d, y, d) over the d with xlo <= xr + d <= xhi (ties to the
///    smallest d), from the same costs; invalid when |d* - dR(x - d*)| > lr_max_diff.
/// 8. Output, fixed point x16 (the OpenCV/DJI convention): 16 d* + s, where s = 0 unless
///    subpixel and m < d* < m+D-1; then, with Cm = C(d*-1), Cp = C(d*+1), the parabola
///    through the three costs has its vertex at (Cm - Cp) / (2 (Cm + Cp - 2 C*)) and
///    s = sign(n) * floor((2 |n| + q) / (2 q)), n = 16 (Cm - Cp), q = 2 (Cm + Cp - 2 C*)
///    (integer division: the vertex x16 rounded half away from zero; |s| <= 8; s = 0 when
///    q = 0). Invalid pixels hold (m - 1) * 16.
///
/// Everything is integer: both backends give bit-identical disparities.
/// `disparity` is (re)allocated as CV_16SC1 of the left image's size; it must not alias
/// either input. Throws Error{InvalidArgument} naming the argument for empty or non-CV_8UC1
/// inputs, inputs of different sizes, or a parameter outside the ranges above.
void sad_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SadParams& p);

/// The columns [xlo, xhi + 1) of a `width`-wide left image that sad_disparity can give a
/// disparity (step 2 above); an empty range when there are none. Left of xlo the right camera
/// cannot show every searched disparity, so those columns are never measured.
cv::Range sad_valid_columns(int width, const SadParams& p);

}  // namespace uav
