// Semi-global matching stereo (Hirschmueller, PAMI 2008) with a census cost, on a rectified
// pair: dense disparity where block matching leaves holes on weak texture.
#pragma once
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// Semi-global matching parameters. Disparities are in pixels of the left (reference) image.
struct SgmParams {
  int num_disparities = 64;  ///< D: disparities searched, 1..256
  int min_disparity = 0;     ///< m: smallest disparity searched, -1024..1024
  int census_width = 9;      ///< cw: odd census window width, 1..15, cw * ch - 1 <= 64
  int census_height = 7;     ///< ch: odd census window height, 1..15
  /// t: a census bit is set only where the centre is brighter by more than t grey levels,
  /// 0..255; t > 0 keeps image noise on flat surfaces out of the codes (they read 0 in both
  /// views and aggregation carries the disparity of their edges in).
  int census_threshold = 4;
  int paths = 4;    ///< aggregation directions: 4 (rows, columns) or 8 (+ diagonals)
  int p1 = 10;      ///< P1: penalty of a 1 px disparity change along a path, 1..4000
  int p2 = 120;     ///< P2: penalty of a larger change, p1..4000
  int p2_edge = 0;  ///< g: P2 reduced across intensity edges (see below); 0 = off
  /// f: the least P2' across an edge (with g > 0), 0..P2; below P1 it is P1. A floor well
  /// above P1 lets a path carry a disparity over the many small edges of a noisy texture.
  int p2_edge_floor = 0;
  /// u: percent margin of the best sum, 0..100; 0 = no check. 5, with lr_max_diff 3: on the
  /// Middlebury 2001/2003 pairs and rendered scenes the densest setting whose bad-2 (empty
  /// counted as wrong) beats the stricter checks (bench/README.md, "Semi-global matching").
  int uniqueness_ratio = 5;
  int lr_max_diff = 3;   ///< largest left-right disparity difference, 0..255; < 0: no check
  bool subpixel = true;  ///< parabola fit on the sums (else integer disparities x16)
  bool median = true;    ///< 3x3 median of the result
};

/// Dense disparity of a rectified pair by semi-global matching.
///
/// For a left pixel (x, y) with disparity d the matching right pixel is (x - d, y).
/// W x H image, D = num_disparities, m = min_disparity, lane k = d - m in 0..D-1.
///
/// 1. Census (each image): rw = (cw - 1) / 2, rh = (ch - 1) / 2. For the window offsets
///    (dx, dy), dy = -rh..rh outer, dx = -rw..rw inner, the centre skipped, in that order:
///    code = (code << 1) | (I(x + dx, y + dy) + t < I(x, y)), coordinates clamped to the image
///    (replicate border). The first offset (top-left) ends in the most significant used bit
///    of the 64-bit code; unused high bits are 0.
/// 2. Cost: lane k of pixel (x, y) is valid when 0 <= x - m - k <= W - 1 (a disparity the
///    right image can show: near the left border only the disparities that fit are
///    searched, there is no blind strip). C(x, y, k) = popcount(codeL(x, y) ^ codeR(clamp(x -
///    m - k, 0, W - 1), y)) (0..63) for every lane: an invalid lane takes the distance to the
///    right image's border column, as the valid lane next to it, so that a path does not
///    carry a preference for the lanes it saw valid first (a fixed high cost there made the
///    horizontal path from the left border favour small disparities over any flat region
///    it then crosses). Only steps 4-7 tell valid lanes from invalid ones.
/// 3. Aggregation along each path direction r (4 paths: (1,0), (-1,0), (0,1), (0,-1); 8 add
///    (1,1), (-1,1), (1,-1), (-1,-1)): where p - r is outside the image L_r(p, k) = C(p, k);
///    else, with Lp = L_r(p - r, .) and M = min_k Lp(k),
///    L_r(p, k) = C(p, k) + min(Lp(k), Lp(k - 1) + P1, Lp(k + 1) + P1, M + P2') - M
///    (terms with lanes outside 0..D-1 left out), P2' = P2 when g = 0, else
///    P2' = max(P1, f, P2 * g / (g + |I(p) - I(p - r)|)) (integer division, left image).
///    L_r <= 64 + P2; S(p, k) = sum_r L_r(p, k) fits 16 bits unsigned.
/// 4. Winner-take-all over the valid lanes: k* = argmin S, ties to the smallest k; S* its sum.
///    Invalid when k* is one of the r = census_width / 4 valid lanes next to invalid ones
///    (lanes [lo, hi] valid: k* > hi - r with hi < D - 1, or k* < lo + r with lo > 0): it
///    matches a right border column, whose census window loses a third or more of its
///    columns and whose distance the invalid lanes beyond take, so it would win wherever the
///    true match is out of view (r = 1 still let the EuRoC standing map grow; 4 cost 1 point
///    of Middlebury density: bench/README.md, "Session 11").
/// 5. Uniqueness (u > 0): S2 = min S over the valid lanes with |k - k*| >= 2 (none: passes);
///    invalid when 100 * S2 <= (100 + u) * S* (as sad_disparity).
/// 6. Sub-pixel: as sad_disparity (parabola through S(k*-1), S*, S(k*+1), vertex x16
///    rounded half away from zero), when both neighbours are valid lanes; else 0.
/// 7. Left-right check (lr_max_diff >= 0): the right view's lane of right pixel xr is
///    kR(xr) = argmin_k S(xr + m + k, y, k) over the k whose pixel is in the image and whose
///    lane is valid (ties to the smallest k), from the same sums; invalid when
///    |k* - kR(x - m - k*)| > lr_max_diff.
/// 8. Output x16 (the OpenCV/DJI convention): 16 (m + k*) + s; invalid pixels hold (m - 1) *
///    16. With median: each pixel not on the image border becomes the median of its 3x3
///    neighbourhood of that output (invalid values take part as the smallest); border pixels
///    keep theirs.
///
/// Everything is integer: both backends give bit-identical disparities.
/// `disparity` is (re)allocated as CV_16SC1 of the left image's size; it must not alias
/// either input. Throws Error{InvalidArgument} naming the argument for empty or non-CV_8UC1
/// inputs, inputs of different sizes, or a parameter outside the ranges above.
void sgm_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p);

}  // namespace uav
