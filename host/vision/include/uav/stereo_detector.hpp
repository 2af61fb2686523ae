// uav::StereoObstacleDetector - the DJI Guidance stereo obstacle method, frame by frame.
//
// Rectify (Bouguet maps, remap kernel) -> SAD disparity -> depth -> ground plane (RANSAC) ->
// per distance band: mask of valid depth closer than the band, mean filter + re-threshold,
// erode/dilate, drop regions smaller than a metric area -> obstacles (split by depth layer,
// fragments merged) -> feasible regions where the UAV (diameter + margin) fits -> 3-D points
// and a height grid on the ground plane.
//
// Frames: pixels are in the *rectified* left image (documented in result.json as
// "pixel_frame": "rectified_left"; for an already rectified rig that is the input image);
// 3-D coordinates in the rectified left camera frame: x right, y down, z forward, metres.
#pragma once
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uav/calibration.hpp"
#include "uav/ground_plane.hpp"
#include "uav/runtime.hpp"
#include "uav/sad_disparity.hpp"
#include "uav/sgm_disparity.hpp"
#include "uav/sift.hpp"

namespace uav {

/// Which matcher gives the disparity of a rectified pair (StereoObstacleDetector::detect;
/// MatcherParams::kind; the knobs named below are MatcherParams' fields).
/// * Sgm: semi-global matching, census cost (sgm_disparity): dense also where texture is
///   weak; the default.
/// * Sad: dense SAD block matching (sad_disparity), the Guidance paper's method.
/// * Sift: SIFT keypoints of both images matched along the same row (|dy| <= 1 px, ratio
///   test, 0 < d <= num_disparities), disparity x_l - x_r (sub-pixel); the sparse points are
///   grown into discs (radius max(sift.disc_min_radius_px, keypoint size / 2)) of their
///   disparity so the band masks and the obstacle extraction group them.
/// * Hybrid: SAD everywhere; each low-texture segment of the left image (connected pixels
///   whose mean |dx| + |dy| over 5x5 is below hybrid.flat_threshold, cut apart at intensity
///   steps between flat surfaces of different shade) gets one plane from its row runs
///   matched to the right image's flat runs (their ends' offsets are the disparities of its
///   vertical edges) and, with hybrid.sift_points, the SIFT points on and beside it,
///   replacing SAD's holes and speckle inside it; a segment without a plane has its SAD
///   speckle cleared (host/stereo/hybrid_fill.hpp). With hybrid.hole_fill, each remaining
///   SAD hole (connected invalid region) is then filled from the SIFT points in and around it
///   when they agree on one plane d = a x + b y + c (RANSAC + least squares, residual <= 1
///   px), inside the hull of the agreeing points; the valid SAD pixels of the region's rim
///   are support points too. With hybrid.texture_threshold > 0, low-texture pixels count as
///   SAD failures as well. That fill is off by default: most remaining holes are occlusion
///   strips beside nearer objects, which it filled with the nearer object's plane (on 20
///   rendered low-texture scenes it made 2.7 % of the background read nearer than it is,
///   against 0.8 % without, and lowered obstacle recall). On rendered scenes the SIFT points
///   change nothing measurable (bench/README.md "Stereo matchers") and cost most of the
///   hybrid's time: hybrid.sift_points = false skips SIFT.
enum class StereoMatcher { Sad, Sift, Hybrid, Sgm };

/// The Sift matcher's SIFT, and the hybrid's SIFT support points.
struct SiftMatchParams {
  /// SiftParams' defaults without the upsampling.
  SiftParams detector = [] {
    SiftParams s;
    s.upsample = false;
    return s;
  }();
  float ratio = 0.8f;               ///< Lowe's ratio of the row-constrained matching
  float disc_min_radius_px = 3.0f;  ///< Sift matcher: smallest disc of a sparse point
};

/// The Hybrid matcher's fill of SAD's holes (see StereoMatcher::Hybrid).
struct HybridParams {
  bool sift_points = true;           ///< SIFT support points join the segment evidence
  bool hole_fill = false;            ///< SIFT-plane fill of the other holes
  int margin_px = 6;                 ///< support points this far around a hole
  int texture_ksize = 9;             ///< window of the low-texture test (odd)
  int texture_threshold = 0;         ///< mean |dx|+|dy| below this also counts as a SAD failure
                                     ///< (0 = off: only SAD holes are filled)
  double min_inlier_fraction = 0.4;  ///< share of support points on the plane
  /// Flat-segment test of the low-texture segments (0 = off); the Sgm matcher's segment_fill
  /// uses it too.
  int flat_threshold = 6;
};

/// The matcher stage: which matcher, the disparity range, each matcher's knobs, and what is
/// cleaned from the matched disparity before anything else reads it.
struct MatcherParams {
  StereoMatcher kind = StereoMatcher::Sgm;  ///< see StereoMatcher
  /// Disparities searched by every matcher; 0 = from the rig: ceil(fx * baseline /
  /// min_range_m) rounded up to a multiple of 16, capped at 256 and at half the image width
  /// (a warning on stderr says when the cap raises the nearest measurable distance). The
  /// detector writes the value into sad.num_disparities and sgm.num_disparities.
  int num_disparities = 0;
  double min_range_m = 0.5;  ///< nearest distance the disparity range must reach, metres
  SadParams sad;             ///< Sad and Hybrid: block 9, prefilter, LR check
  /// Sgm: census 9x7, 4 paths, P1 10, P2 120, P2 reduced across intensity edges (p2_edge 8)
  /// down to a floor of 60. Without the floor (session 10) a path crossed the edge between a
  /// textured surface and a featureless one (the sky above the SITL wall course) for P1 alone,
  /// the featureless side kept its random noise matches, and the obstacle fan, which reads the
  /// nearest of them, saw a phantom at the range's near end (the closed loop stopped 5.4 m
  /// short of the wall). With the floor the featureless side keeps its edge's disparity
  /// (bench/README.md "Session 12"; SgmNearEnd.SkyAboveTheWallCourseGivesNoPhantomWithTheDefaults).
  SgmParams sgm = [] {
    SgmParams s;
    s.p2_edge = 8;
    s.p2_edge_floor = 60;
    return s;
  }();
  /// Sgm: fattened depth edges given back to the farther surface (stereo/edge_snap.hpp): a
  /// pixel within half a census window of a disparity more than this fraction farther takes
  /// it where a short strip through the pixel matches it better. 0 = off, the default: 0.15
  /// raised the wide-baseline and near rigs by up to 0.04 of recall but cost the narrow
  /// baseline's textured, hanging and mixed sets 0.02-0.03 (bench/README.md, "Session 16").
  double sgm_edge_snap_ratio = 0.0;
  SiftMatchParams sift;  ///< Sift and Hybrid
  HybridParams hybrid;   ///< Hybrid
  /// Sgm: each low-texture segment also gets the hybrid's plane from its row runs (see
  /// Hybrid), replacing SGM's values inside it; a segment without a plane keeps them.
  bool segment_fill = true;
  /// Sgm's segment fill: a run end's evidence counts only where SGM's disparity at that pixel
  /// is invalid or within this many pixels of it (0 = every run end counts), so that a plane
  /// from mismatched runs does not overwrite SGM's answer on a face smooth at pixel scale
  /// (stereo/hybrid_fill.hpp). Off by default: 1 px removed 18 % of the false boxes on the
  /// seeds it was tried on but cost up to 0.07 of recall on unseen ones (bench/README.md
  /// "Session 9").
  float segment_fill_agree_px = 0.0f;
  /// SAD speckles: connected patches of the disparity (4-neighbours within 1 px) smaller than
  /// this many pixels are invalidated before anything else reads the disparity. On rendered
  /// flights they are isolated mismatches on far, faint texture that become phantom obstacles
  /// close to the vehicle; on real images (EuRoC) much of the far field is such small islands
  /// and the map loses it, so it is off by default. -1 = max(20, W H / 8000); 0 = off.
  int speckle_max_px = 0;
};

/// The distance bands and the obstacle extraction in each.
struct BandParams {
  std::vector<double> distances_m{2.0, 4.5};  ///< distance bands, ascending, metres
  double min_obstacle_area_m2 = 0.08;         ///< regions smaller than this are dropped
  int mean_ksize = 5;                         ///< mean filter of the band mask
  int erode_ksize = 3;                        ///< erosion of the band mask
  int dilate_ksize = 3;                       ///< dilation of the band mask
  double depth_split_ratio = 0.15;            ///< depth gap (relative) that splits an obstacle
  /// Mixed pixels of the matched disparity (SGM, SAD, hybrid): a strip at most half a matching
  /// window wide between a jump to a nearer surface on one side and to a farther one on the
  /// other, jumps of more than this fraction of its own disparity (host/stereo/
  /// mixed_pixels.hpp), takes no part in the bands and obstacles: it lies at no surface's
  /// depth and would become a thin obstacle beside the real one. The disparity, the depth and
  /// the 3-D points keep it (the points have the flying-pixel test). 0 = off.
  double mixed_pixel_ratio = 0.1;
  /// Planar surfaces refit before the band masks: each depth-continuous surface whose
  /// disparities one plane explains (within the matcher's noise) takes the plane's depths in
  /// the bands and obstacles (host/stereo/surface_planes.hpp); `depth` and the 3-D points
  /// keep the matched values.
  bool refit_planes = true;
  /// Obstacles that straddle a band's far edge: a depth-continuous surface whose disparities
  /// (10th to 90th percentile) all lie within this many times the matcher's disparity noise
  /// (StereoObstacleDetector::disparity_sigma_px, 0.4 px for SGM) of the edge's disparity,
  /// some on either side, is one face read with the matcher's noise around the edge. It is
  /// judged whole by its median: nearer than the edge, all its pixels make one obstacle (no
  /// fragment cut off by the threshold); at or beyond it, none of it is an obstacle of the
  /// band. A surface that crosses the edge by its shape (a face receding through it) spans
  /// more than the noise and keeps its nearer part. Always off for a given disparity or depth
  /// (detect_from_disparity, detect_from_depth), whose noise is not the matcher's. 0 = off,
  /// the default: with 2 it raised precision on the tuning seeds but cost recall on 13 of the
  /// 28 unseen rigs (bench/README.md, session 13 of issue 14).
  double edge_noise_multiple = 0.0;
};

/// The vehicle that has to pass: the feasible regions and the blocked bands.
struct VehicleParams {
  double diameter_m = 0.6;  ///< vehicle size
  double margin_m = 0.2;    ///< safety margin around obstacles
};

/// The ground plane fit (RANSAC) and its removal from the bands.
struct GroundParams {
  bool remove = true;         ///< fit the ground plane and drop it
  double tolerance_m = 0.12;  ///< points this close to the plane are ground
};

/// The 3-D points and the height grid.
struct GridParams {
  double cell_m = 0.3;        ///< height grid cell
  double max_range_m = 20.0;  ///< points beyond are ignored in 3-D outputs
  /// Mixed ("flying") pixels at depth edges: a pixel whose disparity differs from one of its
  /// 4-neighbours' by more than this fraction of its own gives no 3-D point (its value is a
  /// blend of the nearer and the farther surface: the streaks behind an obstacle's edge that
  /// otherwise become phantom map cells). 0 = off. The depth image keeps it.
  double flying_pixel_ratio = 0.1;
};

/// Everything the detector can be told, grouped by stage. Defaults follow the Guidance paper
/// where it gives numbers and work on real drone images otherwise.
struct StereoParams {
  /// Bit depth of 16-bit input pairs (8..16; 0 = the highest set bit of the pair): both views
  /// are scaled to 8 bits alike (image_io.hpp, input_bit_depth).
  int input_bits = 0;
  MatcherParams matcher;  ///< disparity: matcher, range, knobs, speckles
  BandParams bands;       ///< distance bands, mask cleaning, obstacles
  VehicleParams vehicle;  ///< UAV size and margin
  GroundParams ground;    ///< ground plane removal
  GridParams grid;        ///< 3-D points and height grid
};

/// One detected obstacle (pixels in the rectified left image).
struct StereoObstacle {
  int id = 0;
  cv::Rect bbox_px;
  double area_px = 0;
  double min_distance_m = 0;  ///< 2nd percentile of z over its pixels (robust minimum)
  double median_distance_m = 0;
  cv::Vec3d centroid_m;  ///< mean of its 3-D points, camera frame
  cv::Vec2d size_m;      ///< metric width and height at the median distance
  std::vector<cv::Point> contour;
};

/// A free region of one band: where the UAV centre can pass at that distance.
struct FeasibleRegion {
  cv::Rect bbox_px;
  cv::Point2d center_px;    ///< the point farthest from any obstacle or the view's edge
  cv::Vec2d direction_deg;  ///< azimuth (right +), elevation (up +) of center_px
  cv::Vec2d size_m;         ///< metric size of the bbox at the band distance
  double clearance_px = 0;  ///< distance of center_px to the nearest blocked pixel
};

/// Everything one band gives.
struct BandResult {
  double max_distance_m = 0;
  double min_area_px = 0;
  std::vector<StereoObstacle> obstacles;
  std::vector<FeasibleRegion> feasible;
  std::optional<cv::Vec2d> steer_deg;  ///< free direction closest to straight ahead
  bool blocked = false;
  cv::Mat mask;  ///< CV_8UC1 obstacle mask after cleaning (255 = obstacle)
};

/// One cell of the height grid: ground-plane coordinates (x across, z forward), metres.
struct GridSummary {
  double cell_m = 0.3;
  cv::Vec2d origin_m;  ///< (x, z) of cell (0, 0)'s corner
  cv::Size size;       ///< cells across (x) and forward (z)
  cv::Mat height_m;    ///< CV_32FC1 robust height above ground per cell (NaN = no data)
  cv::Mat risk;        ///< CV_32FC1 0..1 from height and distance
  int occupied_cells = 0;
};

/// Per-stage wall-clock times of one frame, milliseconds. The 3-D points and height grid
/// (reconstruct) run beside the obstacles' surface labelling: their time is inside obstacles
/// too, and the stages can add up to more than the total.
struct StereoTiming {
  double rectify = 0, disparity = 0, sift = 0, ground = 0, obstacles = 0, feasible = 0,
         reconstruct = 0, total = 0;
};

/// The disparity range a detector searches: min_disparity, num_disparities, and the nearest
/// distance it reaches, fx * baseline / (min_disparity + num_disparities - 1), metres.
struct DisparityRange {
  int min_disparity = 0, num_disparities = 0;
  double min_range_m = 0;
};

/// The whole result of one frame.
struct StereoResult {
  std::string matcher;  ///< "sgm", "sad", "sift", "hybrid"; "input" for given disparity/depth
  DisparityRange disparity_range;
  std::string backend;
  cv::Size image_size;
  StereoTiming timing;
  double valid_fraction = 0;
  int sift_points = 0;  ///< matched SIFT support points (Sift / Hybrid matchers)
  /// The frame's disparity noise measured on the matcher's output (second differences of
  /// smooth row triplets, host/vision/stereo/disparity_noise.hpp), pixels; NaN when too few
  /// qualify, for the sift matcher and for given disparity or depth.
  double disparity_noise_px = std::numeric_limits<double>::quiet_NaN();
  std::optional<GroundPlane> ground;
  /// How the ground was looked for (ground.remove): "pose" (normal within 20 degrees of the
  /// up direction the pose gives, StereoObstacleDetector::set_expected_up) or "search" (within
  /// 60 degrees of the camera's -y); empty when ground.remove is off.
  std::string ground_source;
  std::vector<BandResult> bands;
  GridSummary grid;
  cv::Mat rectified_left, rectified_right;  ///< CV_8UC1 (empty when disparity/depth given)
  cv::Mat disparity16;                      ///< CV_16SC1 x16 (empty when depth given)
  cv::Mat depth;                            ///< CV_32FC1 metres, 0 = invalid
  cv::Mat ground_mask;                      ///< CV_8UC1 255 = ground
  std::vector<cv::Point3f> points;          ///< 3-D points (subsampled), camera frame
  std::vector<cv::Vec3b> point_colors;      ///< BGR, grey from the rectified left
};

/// Runs the stereo method on frames of one rig. Single-threaded object: use one per thread
/// (all may share one Runtime).
class StereoObstacleDetector {
 public:
  /// Validates params against the rig (bands ascending and > 0, UAV not wider than the view
  /// at the nearest band, ...) and builds the rectification maps once. Throws
  /// Error{InvalidArgument} naming the parameter.
  StereoObstacleDetector(Runtime& rt, const StereoCalibration& calib, StereoParams params);

  /// From an unrectified (or already rectified) grey or colour pair of the calibrated size.
  StereoResult detect(const cv::Mat& left, const cv::Mat& right);
  /// From a disparity image of the rectified left view (CV_16SC1 x16, or CV_16UC1 x16 as the
  /// Guidance unit delivers; 0 or negative = invalid). `left` (optional) is for pictures.
  StereoResult detect_from_disparity(const cv::Mat& disparity16, const cv::Mat& left = {});
  /// From a depth image of the rectified left view (CV_32FC1 metres, 0 = invalid).
  StereoResult detect_from_depth(const cv::Mat& depth, const cv::Mat& left = {});

  const RectifiedStereo& rig() const { return rig_; }
  /// The disparity range in use (also in every StereoResult).
  DisparityRange disparity_range() const;
  /// Disparity noise of the matcher in use, pixels: one standard deviation of the disparity
  /// error, outliers beyond 2 px left out, taken at the high end of what uav_eval_sgm measures
  /// for SGM (0.26-0.41 px on Middlebury 2001/2003 and rendered scenes, bench/README.md
  /// "Semi-global matching"): 0.4 for sgm, sad and hybrid, 0.5 for sift.
  double disparity_sigma_px() const;
  /// Distance up to which a point's depth uncertainty sigma_z = z^2 sigma_d / (fx B) stays
  /// within `max_sigma_m`: sqrt(max_sigma_m fx B / sigma_d), metres.
  double max_map_range(double max_sigma_m) const;
  /// Angle between neighbouring 3-D points of StereoResult::points (every kPointStepPx-th pixel
  /// in x and y): kPointStepPx / fx, radians (GlobalMapParams::point_spacing_rad).
  double point_spacing_rad() const;
  /// The disparity sigma a map should give this frame's points, pixels. The noise the frame
  /// measures beyond a lossless frame's (StereoResult::disparity_noise_px against
  /// kReferenceNoisePx, what lossless rendered frames with 1 grey level of sensor noise measure
  /// at 320x240 and 640x480) is extra noise (compression, a noisier sensor), independent of the
  /// matcher's, so the two add in quadrature:
  ///   sigma^2 = disparity_sigma_px()^2 + kNoiseScale^2 max(0, measured^2 - kReferenceNoisePx^2)
  /// where kNoiseScale converts the measure into the error against the truth (on lossless
  /// rendered frames 0.21 px of error, robust sigma, for 0.08 px measured). JPEG q70 frames
  /// measure 0.12-0.14 px and get about 0.5 px (their error against the truth is 1.5 x the
  /// lossless one's; bench/README.md, issue 16), so their points spread wider and the map
  /// trusts them to a shorter depth. disparity_sigma_px() when nothing was measured.
  double frame_disparity_sigma_px(const StereoResult& result) const;
  static constexpr double kReferenceNoisePx = 0.08;
  static constexpr double kNoiseScale = 2.6;
  static constexpr int kPointStepPx = 2;
  const StereoParams& params() const { return params_; }

  /// The world's up direction in the rectified left camera frame (any length), from the pose
  /// of the frames detected next; nullopt: unknown. With it the ground fit accepts normals
  /// within kPoseGroundToleranceDeg of it (the ground's own slope and the attitude's error),
  /// so a camera pitched down far keeps ground removal and a wall is never taken for ground;
  /// without it, normals within kSearchGroundTiltDeg of the camera's -y.
  void set_expected_up(const std::optional<cv::Vec3d>& up_camera) { expected_up_ = up_camera; }
  static constexpr double kPoseGroundToleranceDeg = 20;
  static constexpr double kSearchGroundTiltDeg = 60;

  /// Called by every detect call as soon as what the obstacle fan reads is known (disparity16,
  /// depth, rectified images, ground and ground_mask), before the bands, obstacles, feasible
  /// regions and 3-D points: a live loop sends its fan from here, a few milliseconds earlier.
  /// The result is the one the call goes on to fill and return; the callback must not keep a
  /// reference to it. An exception it throws ends the detect call. Empty: none.
  using DepthReady = std::function<void(const StereoResult& partial)>;
  void set_depth_ready(DepthReady fn) { depth_ready_ = std::move(fn); }

 private:
  /// The bands, obstacles and 3-D outputs of r's depth; pixels of the mask `not_obstacle_of`
  /// makes (CV_8UC1, optional; run beside the ground fit) take no part in them.
  void finish(StereoResult& r, double t_start_ms,
              const std::function<cv::Mat()>& not_obstacle_of = {});
  /// r's 3-D points and height grid (from its depth and ground plane).
  void reconstruct(StereoResult& r) const;

  Runtime& rt_;
  StereoCalibration calib_;
  RectifiedStereo rig_;
  StereoParams params_;
  std::optional<cv::Vec3d> expected_up_;
  DepthReady depth_ready_;
};

}  // namespace uav
