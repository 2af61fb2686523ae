// Hybrid matcher's segment fill: low-texture segments of the left image get one disparity
// plane from their row runs matched to the right image and the SIFT points on their edges.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "stereo/disparity_plane.hpp"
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
  int edge_search_px = 6;            ///< SIFT points this far beside a segment count for it
  float run_intensity_tol = 4.0f;    ///< matched runs' mean grey levels differ by at most this
  float max_residual_px = 2.0f;      ///< inlier tolerance of the plane, pixels of disparity
  double min_inlier_fraction = 0.5;  ///< share of a segment's edge evidence on the plane
  double min_side_fraction = 0.3;    ///< share of each side's (left / right) evidence on it
  double min_side_evidence = 0.2;    ///< a side votes when its evidence count is >= this x rows
  double max_sad_smooth = 0.6;       ///< segments with this share of smooth SAD are kept as is
  double max_slant = 1.5;      ///< |dd/dx|, |dd/dy| <= max_slant * d / focal_px (tan of the slant)
  bool keep_unfilled = false;  ///< a segment without a plane keeps its values (dense matchers)
  /// Dense matchers: a run end's evidence counts only where the matched disparity at that
  /// pixel is invalid or within this many pixels of it (0 = off; see below).
  float matched_agree_px = 0.0f;
  double focal_px = 450;  ///< focal length of the rectified rig, pixels
};

/// Fills the low-texture segments of a rectified pair's SAD disparity (CV_16SC1 x16, invalid
/// < min_disparity * 16), in place. `left` and `right` are the rectified CV_8UC1 views.
///
/// Segments: 4-connected regions of flat_mask(left) (host/stereo/flat_runs.hpp: the
/// flatness test with texture_ksize / texture_threshold / edge_threshold, cut at intensity
/// steps above step_threshold) of at least min_segment_px pixels (0: max(64, W * H / 1536),
/// 200 at 640x480; smaller flat patches are the smooth spots of textured surfaces, where SAD
/// is better than a plane). Inside a segment SAD has no texture to match: holes, or speckle
/// that passed its texture test on noise. A segment where at least max_sad_smooth of the
/// pixels have a smooth SAD answer (valid, right and lower neighbours valid and within 1 px)
/// is left to SAD.
///
/// Evidence: every row run of a segment is matched to the right view's flat runs of the same
/// row (match_flat_run: same mean grey level within run_intensity_tol, same length within the
/// slant bound, exactly one candidate); the offsets of the two runs' ends are the disparities
/// of the run's left and right edge (one end only for a run cut by the image border). The
/// flatness test erodes both views alike, so this needs no SAD at the silhouette, where SAD's
/// window mixes the flat face with the occluded or occluding background beside it. SIFT
/// support points on a segment or within edge_search_px beside it along their row count too.
/// Horizontal edges give none (a horizontal shift does not move them). With
/// matched_agree_px > 0 (a dense matcher's disparity, e.g. SGM's) a run end whose disparity
/// differs from the matched one at that pixel by more than matched_agree_px is left out: a
/// run end lies within a census window of its intensity edge, where the matcher has texture
/// to match, and a run matched to the wrong right run (on a frame whose bars are smooth at
/// pixel scale: planes at 1.7-3.4 m on a 2.6 m frame) disagrees with it there.
///
/// One plane d = a x + b y + c is fitted to the evidence (RANSAC over constants and triples,
/// |residual| <= max_residual_px, least-squares refit), its slopes bounded by
/// max_slant * d / focal_px. It is accepted when it holds at least min_inlier_fraction of the
/// evidence and, on each side whose evidence count reaches min_side_evidence x the segment's
/// height (segments at the image border may have one side only), at least min_side_fraction
/// of that side's. An edge shared by two segments (another segment within 2 edge_search_px
/// beyond the run's end) belongs to one of them: pass 1 fits every segment on its unshared
/// edges only; pass 2 refits it adding the shared evidence its own pass-1 plane explains, or
/// that the neighbour's pass-1 plane does not explain (a low-texture box in front of another
/// one keeps the edge between them, the one behind does not). Every pixel of an accepted
/// segment gets the plane's disparity (x16) where it lies inside (min_disparity,
/// min_disparity + num_disparities]; a segment without a plane (and not left to SAD) is set
/// invalid (min_disparity * 16 - 16): SAD's values there are noise. Non-segment pixels keep
/// their SAD value. Deterministic. Returns the number of pixels filled.
int fill_low_texture_segments(Runtime& rt, cv::Mat& disparity16, const cv::Mat& left,
                              const cv::Mat& right, const std::vector<SupportPoint>& pts,
                              int min_disparity, int num_disparities, const SegmentFillParams& p);

/// What fill_low_texture_segments decides from the two views alone: the flat segments (labels
/// of the left view, CV_32SC1) and, for each segment of at least min_segment_px, its box and
/// its plane if one was accepted. Planning reads no disparity unless matched_agree_px > 0, so
/// a pipeline can plan while its matcher runs.
struct SegmentFillPlan {
  struct Segment {
    int label = 0;
    cv::Rect box;
    bool has_plane = false;
    DisparityPlane plane;
  };
  cv::Mat labels;
  std::vector<Segment> segments;  ///< in label order
  int min_disparity = 0, num_disparities = 0;
};

/// The first half of fill_low_texture_segments: segments, evidence and planes. `matched` (the
/// dense matcher's disparity, CV_16SC1 x16) is read only when p.matched_agree_px > 0 and must
/// then be given (std::invalid_argument otherwise).
SegmentFillPlan plan_low_texture_segments(Runtime& rt, const cv::Mat& left, const cv::Mat& right,
                                          const std::vector<SupportPoint>& pts, int min_disparity,
                                          int num_disparities, const SegmentFillParams& p,
                                          const cv::Mat& matched = cv::Mat());

/// The second half: the disparity of each planned segment, in place (see above); returns the
/// number of pixels filled. plan_low_texture_segments + this = fill_low_texture_segments.
int apply_low_texture_segments(const SegmentFillPlan& plan, cv::Mat& disparity16,
                               const SegmentFillParams& p);

}  // namespace uav::stereo
