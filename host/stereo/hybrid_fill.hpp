// Hybrid matcher's segment fill: low-texture segments of the left image get one disparity
// plane from the SAD disparities at their vertical silhouette edges and the SIFT points there.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "stereo/sift_stereo.hpp"
#include "uav/runtime.hpp"

namespace uav::stereo {

/// Settings of fill_low_texture_segments.
struct SegmentFillParams {
  int texture_ksize = 5;             ///< window (odd) of the flatness test (low_texture_mask)
  int texture_threshold = 6;         ///< mean |dx| + |dy| below this (grey levels) is flat
  int edge_threshold = 0;            ///< and its 3x3 mean below this (cuts weak edges; 0 = off)
  int step_threshold = 2;            ///< cut where the 3x3 mean intensity steps more (0 = off)
  int min_segment_px = 0;            ///< smaller flat segments are left alone (0 = auto)
  int edge_search_px = 6;            ///< SAD edge disparity is looked for this far outside a run
  float max_residual_px = 1.0f;      ///< inlier tolerance of the plane, pixels of disparity
  double min_inlier_fraction = 0.5;  ///< share of a segment's edge evidence on the plane
  double min_side_fraction = 0.3;    ///< share of each side's (left / right) evidence on it
  double min_side_evidence = 0.2;    ///< a side votes when its evidence count is >= this x rows
  double max_sad_smooth = 0.6;       ///< segments with this share of smooth SAD are kept as is
  double max_slant = 1.5;  ///< |dd/dx|, |dd/dy| <= max_slant * d / focal_px (tan of the slant)
  double focal_px = 450;   ///< focal length of the rectified rig, pixels
};

/// Fills the low-texture segments of a rectified pair's SAD disparity (CV_16SC1 x16, invalid
/// < min_disparity * 16), in place.
///
/// Segments: 4-connected regions of low_texture_mask(left, texture_ksize, texture_threshold)
/// (and of low_texture_mask(left, 3, edge_threshold) when that is > 0: it cuts segments at
/// weak edges; on rendered scenes it raised low-texture recall and lowered textured recall),
/// cut apart where the 3x3 mean intensity differs from a 4-neighbour's by more than
/// step_threshold grey levels (two flat surfaces of slightly different shade touching in the
/// image, such as a box behind a pole, are two segments with their own planes), of at least
/// min_segment_px pixels (0: max(64, W * H / 1536), 200 at 640x480; smaller flat patches are
/// the smooth spots of textured surfaces, where SAD's answer is better than a plane's). A segment
/// where at least max_sad_smooth of the pixels have a smooth SAD answer (valid, right and lower
/// neighbours valid and within 1 px) is left to SAD. Inside one, SAD has no texture to match
/// (holes, or speckle that passed its texture test on noise); its silhouette edges are textured and
/// move with the surface that owns them, the nearer one. Evidence: for each row run [xs, xe]
/// of a segment, the valid SAD disparity nearest to the run outside it within edge_search_px
/// on the left (x < xs) and on the right (x > xe), and the SIFT support points within
/// edge_search_px of the segment along their row. Horizontal edges give none (a horizontal
/// shift does not move them). One plane d = a x + b y + c is fitted to the evidence (RANSAC
/// over constants and triples, |residual| <= max_residual_px, least-squares refit), its
/// slopes bounded by max_slant * d / focal_px. It is accepted when it holds at least
/// min_inlier_fraction of the evidence and, on each side whose evidence count reaches
/// min_side_evidence x the segment's height (segments at the image border or in SAD's
/// invalid left strip may have one side only), at least min_side_fraction of that side's.
/// An edge shared by two segments (another segment within 2 edge_search_px beyond the
/// evidence pixel) belongs to one of them: pass 1 fits every segment on its unshared edges
/// only; pass 2 refits it adding the shared evidence its own pass-1 plane explains, or that
/// the neighbour's pass-1 plane does not explain (a low-texture box in front of another one
/// keeps the edge between them, the one behind does not). Every pixel of an accepted segment
/// gets the plane's disparity (x16) where it lies inside (min_disparity, min_disparity +
/// num_disparities]. Other segments and all non-segment pixels keep their SAD value.
/// Deterministic. Returns the number of pixels filled.
int fill_low_texture_segments(Runtime& rt, cv::Mat& disparity16, const cv::Mat& left,
                              const std::vector<SupportPoint>& pts, int min_disparity,
                              int num_disparities, const SegmentFillParams& p);

}  // namespace uav::stereo
