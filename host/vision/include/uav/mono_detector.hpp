// uav::MonoObstacleDetector - the monocular method of Lee et al. ("Obstacle avoidance for
// small UAVs using monocular vision"): two frames of one moving camera with known poses;
// MOPS gives obstacle outlines, SIFT points inside them; both are matched (ratio test plus the
// epipolar constraint the known motion gives), triangulated, and merged into 3-D obstacles
// classified as closed, convex, concave or open by comparing the outline distance DM with the
// interior distance DS (the paper's equations 4-6). Faces smooth at pixel scale, which give
// neither corners nor points, get their outline from their silhouette (a plane sweep of its
// boundary between the views) and, without interior points, DS from a photometric sweep of
// their interior.
//
// Results are in the CUR (second) frame: pixels of CUR's image, 3-D in CUR's camera frame
// (x right, y down, z forward, metres).
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "uav/mops.hpp"
#include "uav/runtime.hpp"
#include "uav/sift.hpp"
#include "uav/triangulation.hpp"

namespace uav {

/// Shape class of a monocular obstacle.
enum class ObstacleKind { Closed, Convex, Concave, Open };
const char* to_string(ObstacleKind k) noexcept;

/// Parameters of the monocular pipeline.
struct MonoParams {
  /// MOPS with a lower strength threshold (2 instead of the paper's 10) and 2000 points per
  /// level instead of 500: weakly textured obstacles (an open frame in front of a contrasty
  /// wall) get outline points at all. The epipolar refinement verifies the extra matches.
  MopsParams mops = [] {
    MopsParams m;
    m.threshold = 2.0f;
    m.keep_per_level = 2000;
    return m;
  }();
  /// Lowe's SIFT with the contrast threshold 0.03 / s (not 0.04 / s) and without the initial
  /// doubling: about a third of the doubled detector's time (the MOPS budget above costs
  /// about what that saves), still more triangulated points than OpenCV's SIFT pipeline.
  /// All keypoints get a descriptor: a budget of the 450 or 700 strongest a frame (450: 18 %
  /// less work a pair) lost an open frame on seeds 7840-7859, and 550 spread by octave and over
  /// an 8 x 8 grid (`budget_grid`) lost two on 7700-8219 (bench/README.md, session 16).
  SiftParams sift = [] {
    SiftParams s;
    s.contrast_threshold = 0.03;
    s.upsample = false;
    return s;
  }();
  /// Ratio test for MOPS matches: 0.8, looser than SIFT's, since a 40 x 40 px MOPS window on a
  /// thin part straddles a background that moves between the views; the epipolar band and the
  /// refinement's correlation check reject the wrong ones.
  float mops_ratio = 0.8f;
  /// Bit depth of 16-bit input frames (8..16; 0 = the highest set bit of the two frames): both
  /// are scaled to 8 bits alike (image_io.hpp, input_bit_depth).
  int input_bits = 0;
  float sift_ratio = 0.6f;   ///< ratio test for SIFT matches (the paper's 0.6)
  bool mutual = true;        ///< keep only mutual best matches
  double epipolar_px = 1.0;  ///< Sampson distance limit from the known motion
  /// Sub-pixel refinement of every match along its epipolar line in CUR (ZNCC scan to the
  /// nearest maximum within +-refine_search_px, then Gauss-Newton on a (2 refine_radius + 1)^2
  /// window of the full resolution images, the CUR window scaled by the point's depth ratio z_prev
  /// / z_cur from a first triangulation); matches whose window correlates below refine_min_zncc are
  /// dropped (wrong matches, and corners made by an occluding edge over a background, whose windows
  /// differ between the views).
  bool refine = true;
  int refine_radius = 6;  ///< 1..31
  double refine_search_px = 4.0;
  double refine_min_zncc = 0.8;
  TriangulationParams triangulation;
  double t1_ratio = 0.10;            ///< T1 = t1_ratio * DM (closed when |DM - DS| <= T1)
  double t2_ratio = 0.35;            ///< T2 = t2_ratio * DM (open when |DM - DS| > T2)
  double cluster_px = 60;            ///< outline points closer than this in the image ...
  double cluster_depth_ratio = 0.1;  ///< ... and this in relative depth join one obstacle
  /// Only points with this many such neighbours link others (density-based clustering: stray
  /// points do not chain obstacles together); the rest join a neighbour's cluster.
  int cluster_core_neighbours = 3;
  int min_outline_points = 6;  ///< smaller clusters are not obstacles
  /// Clusters of 3 or more points whose boxes are this close and whose median depths are
  /// within cluster_depth_ratio are parts of one outline (a frame's posts and beams).
  double part_gap_px = 100;
  double interior_shrink = 0.7;  ///< interior = hull shrunk to this scale around its centre
  /// Ground removal before clustering: a RANSAC plane through all points whose normal is within
  /// ground_max_tilt_deg of up_camera and which lies below the camera; its inliers are not
  /// outline points. up_camera is "up" in the CUR camera frame: the default -y assumes a
  /// roughly level camera (pitch and roll within ground_max_tilt_deg); give the attitude's up
  /// vector otherwise.
  bool remove_ground = true;
  cv::Vec3d up_camera{0, -1, 0};
  double ground_max_tilt_deg = 20;
  /// Inlier distance to the plane along the point's ray (its depth against where its ray meets
  /// the plane): this ...
  double ground_tolerance_m = 0.05;
  double ground_tolerance_ratio = 0.06;  ///< ... plus this times the point's depth z
  int ground_min_points = 15;            ///< fewer inliers: no ground plane
  bool concurrent = true;                ///< run the MOPS and SIFT branches concurrently
  /// Outlines from silhouettes of flat faces (host/mono/silhouettes.hpp): a near face smooth
  /// at pixel scale gives neither corners nor points inside, but its boundary against the
  /// background moves with its depth between the views.
  bool silhouettes = true;
  /// Flat mask: mean gradient over (2 r + 1)^2 pixels ...
  int flat_radius = 4;
  /// ... and a second mask over (2 r + 1)^2 with this r (0: none), whose faces are added: r = 2
  /// keeps a flat core in a bar 10-15 px wide (a far frame's post), r = 4 keeps a near smooth
  /// face in one piece.
  int thin_flat_radius = 2;
  float flat_max_gradient = 16;  ///< ... below this (|Sobel_x| + |Sobel_y|, 8x grey levels)
  /// Smaller flat parts are no face, except those of at least half this around a hole of this
  /// (a frame's thin flat bars: at 6-7 m a bar 0.12-0.2 m wide keeps a flat core of a few px).
  int flat_min_area_px = 1600;
  int silhouette_band_px = 6;         ///< band inside and outside the boundary that is swept
  double silhouette_min_score = 0.8;  ///< share of band pixels whose flatness PREV confirms
  double silhouette_min_contrast = 0.12;
  /// Outlines with fewer interior points than this get DS from a photometric plane sweep of
  /// their interior (mono::interior_depth) where it finds a distinct depth.
  int interior_min_points = 10;
  /// Outlines with at least interior_min_points but fewer than this interior points, not
  /// `open`, are swept as well, and take the sweep's depth where it says `open`: a frame's own
  /// bars, seen at an angle inside its shrunk hull, give a few points at DM (near the epipole
  /// with a pixel of matching error up to 25 % of their depth, the most the triangulation
  /// keeps), while the sweep of the whole hole finds the background behind it; a solid face's
  /// interior correlates at its own depth and gives no `open`.
  int interior_few_points = 20;
  double interior_min_zncc = 0.5;  ///< correlation the sweep's best depth needs
  /// Outlines near the epipole: MOPS points the triangulation rejects for low parallax or depth
  /// uncertainty only, with an uncertainty (relative depth error per pixel) up to this, cluster
  /// among themselves and join the outline they touch at their depth, or make one of their own.
  double coarse_max_depth_uncertainty = 2.0;
  double interior_min_sd = 4;  ///< grey-level sd below this: a flat interior, no sweep  ///< best
                               ///< score above the sweep's median score
};

/// A flat face found by its silhouette (see MonoParams::silhouettes).
struct SilhouetteFace {
  std::vector<cv::Point2f> outline;    ///< convex hull of the face, CUR pixels
  std::vector<cv::Point3d> outline_m;  ///< those points at the face's depth, CUR camera frame
  double depth_m = 0;                  ///< z of the plane that fits the silhouette best
  double score = 0;                    ///< share of boundary pixels PREV confirms at that depth
  int area_px = 0;                     ///< flat pixels of the face
};

/// A 3-D point with where it came from.
struct MonoPoint {
  cv::Point2f pixel;  ///< in CUR's image
  cv::Point3d point;  ///< CUR's camera frame
  bool from_mops = false;
  /// Relative depth error |dz| / z that one pixel of matching error causes (the triangulation's
  /// TriangulatedPoint::depth_uncertainty, from the parallax at the point); 0: not known.
  double depth_uncertainty = 0;
};

/// One merged obstacle.
struct MonoObstacle {
  int id = 0;
  ObstacleKind kind = ObstacleKind::Closed;
  cv::Rect2d bbox_px;
  /// Convex hull of its MOPS points or of its flat faces' silhouettes, CUR pixels.
  std::vector<cv::Point2f> outline;
  double outline_distance_m = 0;  ///< DM: median depth of the outline points
  /// DS: median depth of the interior points (SIFT, other clusters' MOPS), or the photometric
  /// sweep's depth (interior_from_sweep); none without evidence (then `closed`).
  std::optional<double> interior_distance_m;
  cv::Vec3d centroid_m;
  cv::Vec3d size_m;  ///< width, height, depth extent of its points
  int outline_points = 0, interior_points = 0;
  /// Points inside the interior region, beyond T2 behind DM, taken for background beside the
  /// obstacle that its hull spilled over, not seen through it (MOPS outlines only): those the
  /// outline's points do not surround (an angular gap over 135 degrees seen from the point, no
  /// points on both horizontal sides, not bound on three sides), and all of them when those are
  /// the majority. They count for DS no more than they let
  /// the photometric sweep run.
  int beside_points = 0;
  /// Outline points near the epipole (MonoParams::coarse_max_depth_uncertainty): rejected by
  /// the triangulation for their parallax alone, they outline a far obstacle ahead; DM comes
  /// from them only when the outline has fewer than min_outline_points others.
  int near_epipole_points = 0;
  /// The outline is the silhouette of flat faces (SilhouetteFace), DM their depth; else the
  /// hull of a cluster of MOPS points.
  bool silhouette = false;
  /// DS from the photometric sweep of the interior (MonoParams::interior_min_points), not from
  /// interior points.
  bool interior_from_sweep = false;
};

/// Statistics of one branch (MOPS or SIFT).
struct BranchStats {
  int keypoints_prev = 0, keypoints_cur = 0, matches = 0, points = 0;
  double ms = 0;
  /// CPU time of the thread that ran the branch, ms (with the silhouettes of one flat mask
  /// each): what balances the branches on a loaded machine, where wall time waits.
  double cpu_ms = 0;
};

/// The whole result.
struct MonoResult {
  std::string backend;
  bool concurrent = true;
  /// merge_ms: wall time of the merge (its points' stage, run beside the last silhouettes, plus
  /// everything after the branches: the faces' stage and the interior sweeps).
  double merge_ms = 0, total_ms = 0;
  BranchStats mops, sift;
  std::vector<MonoPoint> points;  ///< accepted triangulated points (both branches)
  std::vector<MonoObstacle> obstacles;
  std::string note;  ///< why the result is empty, when it is
  /// Matches (prev, cur pixels; cur refined along the epipolar line when MonoParams::refine).
  std::vector<std::pair<cv::Point2f, cv::Point2f>> mops_matches, sift_matches;
};

/// Runs the monocular method. Single-threaded object (it starts its own branch threads); use
/// one per thread, all on one Runtime.
class MonoObstacleDetector {
 public:
  MonoObstacleDetector(Runtime& rt, PinholeCamera camera, MonoParams params = {});

  /// Frames PREV and CUR (grey or colour) with their camera-to-world poses. A camera with
  /// distortion has both frames undistorted first (cv::remap to the camera
  /// cv::getOptimalNewCameraMatrix gives with alpha 0: no border without image); every result
  /// pixel is mapped back into the input images. Throws
  /// Error{InvalidArgument} for identical camera centres (no baseline), non-finite poses, or
  /// images of different sizes; blank images or too few matches give an empty result whose
  /// `note` says why.
  MonoResult detect(const cv::Mat& prev, const cv::Mat& cur, const Eigen::Isometry3d& pose_prev,
                    const Eigen::Isometry3d& pose_cur);

 private:
  Runtime& rt_;
  PinholeCamera camera_;
  MonoParams params_;
  /// With distortion: the undistorted camera and the remap maps of the last image size.
  cv::Matx33d undistorted_K_;
  cv::Mat undistort_x_, undistort_y_;
  /// The float frames of the last call (the refinement's), kept so that the next call of the
  /// same size reuses their memory instead of faulting in fresh pages.
  cv::Mat prev_f_, cur_f_;
  /// The frames' flat gradients (the silhouettes'), kept for the same reason.
  cv::Mat gradient_[2];
  /// The scratch images of the two silhouette tasks (mean gradient, both masks, labels).
  cv::Mat flat_scratch_[2][4];
};

/// The paper's rule (equations 4-6): closed when |DM - DS| <= T1, convex (DS < DM) or concave
/// (DS > DM) when <= T2, beyond T2 open (DS > DM: one sees through) or convex; T1 = t1_ratio
/// DM, T2 = t2_ratio DM.
ObstacleKind kind_from_distances(double dm, double ds, const MonoParams& p);

/// The interior of an outline: its hull shrunk by p.interior_shrink about its centroid (so
/// points on the outline itself are not taken for the inside), CUR pixels.
std::vector<cv::Point2f> interior_region(const MonoObstacle& o, const MonoParams& p);

/// The merge step alone (for tests): drops the MOPS points on the ground plane (RANSAC over
/// all points, see MonoParams::remove_ground), clusters the rest into outlines (neighbours
/// within cluster_px in CUR's image and cluster_depth_ratio in depth; clusters too small for an
/// outline join the outline above or below them at their depth, e.g. a frame's upper bars; a
/// far obstacle chained to the wall's cluster by noisy depths is split off it; points less than
/// 0.25 m above the plane outside the columns of their cluster's other points are ground beside
/// its foot and left out); drops the faces whose
/// outline's mean point lies on (or below) that plane and joins faces that touch at one depth into
/// one silhouette outline; where a MOPS outline and a silhouette outline overlap at one depth
/// keeps the larger. The interior of an outline is its hull shrunk by interior_shrink; its
/// points are the SIFT points and the off-ground MOPS points of other clusters in it (DS:
/// their median depth), except, in a MOPS outline, points beyond T2 behind DM that its points
/// do not surround (MonoObstacle::beside_points; the directions of a border of an `image` of
/// that size which the outline reaches count as covered); the class is the paper's rule on DM
/// vs DS, `closed` without interior points. `coarse` are MOPS points near the epipole
/// (MonoObstacle::near_epipole_points): off the ground, clustered among themselves, they join
/// the outline they touch at their depth or make outlines of their own; they are never interior
/// evidence. `ground`, when given, receives the ground plane (n, d; zeros when none).
std::vector<MonoObstacle> merge_obstacles(const std::vector<MonoPoint>& mops,
                                          const std::vector<MonoPoint>& sift, const MonoParams& p,
                                          const std::vector<SilhouetteFace>& faces = {},
                                          cv::Size image = {},
                                          const std::vector<MonoPoint>& coarse = {},
                                          cv::Vec4d* ground = nullptr);

/// merge_obstacles in two stages, so that the first can run while the silhouettes are still
/// being found: merge_points (the ground plane, the outlines of the MOPS clusters and their
/// classes), then merge_faces (the faces' outlines, classified and joined to those). For the
/// same inputs merge_faces(merge_points(mops, sift, p, image, coarse), sift, faces, p) is
/// merge_obstacles(mops, sift, p, faces, image, coarse).
struct PointOutlines {
  std::vector<MonoObstacle> obstacles;    ///< the MOPS outlines, classified, not yet numbered
  std::vector<MonoPoint> outline_points;  ///< the off-ground MOPS points (and coarse that joined)
  std::vector<std::size_t> sift_off;      ///< indices of the off-ground SIFT points
  cv::Vec4d ground = cv::Vec4d(0, 0, 0, 0);  ///< the ground plane (n, d; zeros when none)
};

PointOutlines merge_points(const std::vector<MonoPoint>& mops, const std::vector<MonoPoint>& sift,
                           const MonoParams& p, cv::Size image = {},
                           const std::vector<MonoPoint>& coarse = {});

/// The second stage; `sift` is the one merge_points was given.
std::vector<MonoObstacle> merge_faces(PointOutlines m, const std::vector<MonoPoint>& sift,
                                      const std::vector<SilhouetteFace>& faces,
                                      const MonoParams& p);

}  // namespace uav
