// Fattened depth edges of a matched disparity given back to the farther surface. A matching
// window (SGM's 9x7 census) that straddles a depth edge takes the nearer surface's disparity
// on its textured side, so the nearer value bleeds about half a window into the background
// beside it, and a sub-pixel ramp joins the two: between two obstacles a narrow gap of
// background then reads as a depth-continuous bridge. Making the pixels near true edges
// invalid does not separate the parts, giving them the true disparity does (bench/README.md,
// "Session 16"); so each pixel that a short strip through it matches better at the farther
// side's disparity takes that disparity.
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

struct EdgeSnapParams {
  int reach_x = 5;  ///< farther disparities looked for within this many pixels along the row
  int reach_y = 4;  ///< and along the column
  /// A farther disparity counts when the pixel's own exceeds it by more than this fraction
  /// (and by at least 1 px). <= 0: off.
  double jump_ratio = 0.15;
  int half_strip = 3;  ///< the test strip: 2 h + 1 pixels across the look direction
  /// The farther disparity wins when its strip cost is below this fraction of the own one's,
  /// and the own one exceeds min_cost_per_px grey levels per strip pixel (image noise; 4
  /// left most of the rendered scenes' fattened pixels untested, bench/README.md "Session 16").
  double better_ratio = 0.6;
  double min_cost_per_px = 1.0;
  short invalid = -16;  ///< values <= invalid are invalid
};

/// Gives the fattened pixels of `disparity16` (CV_16SC1 x16) the farther side's disparity, in
/// place. For each valid pixel, the smallest valid disparity within reach_x along its row is
/// tested on a column strip through it (the sum over the strip of |left - right(x - d)|, the
/// right image interpolated linearly), and if that does not win, the smallest within reach_y
/// along its column on a row strip; every test reads the input disparity, not the updated
/// one. `left` and `right` are the rectified CV_8UC1 views. Returns the count of pixels changed.
int snap_fattened_edges(cv::Mat& disparity16, const cv::Mat& left, const cv::Mat& right,
                        const EdgeSnapParams& p);

}  // namespace uav::stereo
