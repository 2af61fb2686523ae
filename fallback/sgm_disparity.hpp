// CPU twin of kernels/sgm_disparity.cl (stages census, cost, aggregate, select, lr, median),
// and the sizes both backends share.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "uav/sgm_disparity.hpp"

namespace uav::fallback {

/// One above any census distance (0..63): the bound of every cost, also of the lanes the right
/// image cannot show (they take its border column's distance).
constexpr int kSgmInvalidCost = 64;

/// Invalid disparity value, (m - 1) * 16.
inline short sgm_invalid(const SgmParams& p) {
  return static_cast<short>((p.min_disparity - 1) * 16);
}

/// Lanes [lo, hi] of column x that are valid (0 <= x - m - k <= W - 1); lo > hi when none.
struct SgmLanes {
  int lo, hi;
};
inline SgmLanes sgm_valid_lanes(int x, int width, const SgmParams& p) {
  const int lo = std::max(0, x - p.min_disparity - width + 1);
  const int hi = std::min(p.num_disparities - 1, x - p.min_disparity);
  return {lo, hi};
}

/// Step 4's border rule: lane k is one of the census_width / 4 valid lanes next to lanes the
/// right image cannot show, so it matches one of the right image's border columns, whose census
/// windows lose a third or more of their columns and whose distance those lanes take (step 2).
/// A winner there is invalid: the lanes beyond share its cost, so it wins wherever the true
/// match is out of view.
inline bool sgm_beside_out_of_view(int k, SgmLanes lanes, const SgmParams& p) {
  const int r = p.census_width / 4;
  return (lanes.hi < p.num_disparities - 1 && k > lanes.hi - r) ||
         (lanes.lo > 0 && k < lanes.lo + r);
}

/// Stage census: 64-bit codes of `img` (CV_8UC1), row-major, for rows [y0, y1).
void sgm_disparity_census(const cv::Mat& img, const SgmParams& p, std::uint64_t* codes, int y0,
                          int y1);

/// P2' of a step whose two pixels have grey levels a and b (step 3 of the public header).
inline int sgm_p2_effective(const SgmParams& p, int a, int b) {
  if (p.p2_edge <= 0) return p.p2;
  const int diff = a > b ? a - b : b - a;
  return std::max(std::max(p.p1, p.p2_edge_floor), p.p2 * p.p2_edge / (p.p2_edge + diff));
}

/// P2' by grey-level step |a - b| (0..255): one division per level, not per pixel.
inline std::array<int, 256> sgm_p2_table(const SgmParams& p) {
  std::array<int, 256> t{};
  for (int i = 0; i < 256; ++i) t[std::size_t(i)] = sgm_p2_effective(p, i, 0);
  return t;
}

/// Stages select and lr of one row from the two halves' sums fw and bw (W x Dp lanes, Dp =
/// D rounded up to 16): steps 4-7 of the public header into `out` (W values x16); `sums`
/// (W x Dp) is scratch and may be bw itself (each lane is read before it is written).
void sgm_disparity_select(const std::uint16_t* fw, const std::uint16_t* bw, int width,
                          const SgmParams& p, std::uint16_t* sums, short* out);

/// Stage median: 3x3 median of `src` into `dst` (both CV_16SC1, same size; border copied).
void sgm_disparity_median(const cv::Mat& src, cv::Mat& dst, int y0, int y1);

/// Whole op (same contract as uav::sgm_disparity). The two halves of the paths (from the
/// top and left, from the bottom and right) run concurrently when two threads are free;
/// results do not depend on it. `disparity` is allocated by the caller.
void sgm_disparity(const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p);

}  // namespace uav::fallback
