// Flat (low-texture) pixels of one view, their row runs, and matching a left run to the right
// view's run of the same surface: the hybrid matcher's evidence inside textureless regions.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/runtime.hpp"

namespace uav::stereo {

/// Settings of flat_mask.
struct FlatMaskParams {
  int ksize = 5;           ///< window (odd) of the flatness test (low_texture_mask)
  int threshold = 6;       ///< mean |dx| + |dy| below this (grey levels) is flat
  int edge_threshold = 0;  ///< and its 3x3 mean below this (0 = off)
  int step_threshold = 2;  ///< not flat where the 3x3 mean steps by more (0 = off)
};

/// Flat pixels of a grey image (CV_8UC1 255 = flat): low_texture_mask(grey, ksize, threshold),
/// and low_texture_mask(grey, 3, edge_threshold) when that is > 0, cleared where the 3x3 mean
/// intensity (box_filter, border replicate) differs from a 4-neighbour's by more than
/// step_threshold grey levels. The step cut separates two flat surfaces of slightly
/// different shade that touch in the image (a box behind a pole): a step of a few grey levels
/// passes the flatness test, whose window averages it with the noise.
cv::Mat flat_mask(Runtime& rt, const cv::Mat& grey, const FlatMaskParams& p);

/// A run of flat pixels of one row: columns [x0, x1] and the mean grey level over it.
struct FlatRun {
  int x0 = 0, x1 = 0;
  float mean = 0;
};

/// The flat runs of row y of `flat` (CV_8UC1, non-zero = flat), means from `grey`.
void flat_runs(const cv::Mat& flat, const cv::Mat& grey, int y, std::vector<FlatRun>& out);

/// Settings of match_flat_run.
struct RunMatchParams {
  int min_disparity = 0, max_disparity = 63;  ///< disparity range, pixels (inclusive)
  float intensity_tol = 4.0f;                 ///< largest difference of the two runs' means
  double max_slant = 1.5;  ///< |dd/dx| <= max_slant * d / focal_px between the two ends
  double focal_px = 450;   ///< focal length of the rectified rig, pixels
};

/// The disparities of a left run's ends, from the right run it matches.
struct RunMatch {
  bool has_left = false, has_right = false;  ///< which ends were measured
  float d_left = 0, d_right = 0;             ///< x0 - x0' and x1 - x1', pixels
};

/// Matches left run `a` (of a row `width` pixels wide) to the right view's flat runs of the
/// same row. The flatness test erodes a flat surface's runs alike in both views, so the ends
/// of its two runs move with the surface's edges and their offsets are the ends'
/// disparities. A candidate run has a mean within intensity_tol of a's and end offsets in
/// [min_disparity, max_disparity]:
/// * a inside the image: both offsets, which must agree within 1 + max_slant * d / focal_px *
///   (x1 - x0) (the run's length changes with the surface's slant only);
/// * a at the left border (x0 = 0, its start unseen): candidates start at the border too;
///   only the right end is measured;
/// * a at the right border: the right view sees at least as much of the surface, so a
///   candidate reaches x1 - d_left - 1 or further; only the left end is measured.
/// Candidates at the border are not used for runs inside the image. Returns true and fills
/// `out` only when exactly one candidate matches (a repeated shade is ambiguous).
bool match_flat_run(const FlatRun& a, const std::vector<FlatRun>& right_runs, int width,
                    const RunMatchParams& p, RunMatch& out);

}  // namespace uav::stereo
