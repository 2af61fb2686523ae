// Obstacle outlines from the silhouettes of flat (untextured) faces: a face with no points
// inside still has a boundary against its background, and where that boundary lies in PREV
// for a given depth says how far the face is.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "mono/sweep_projection.hpp"
#include "uav/mono_detector.hpp"

namespace uav::mono {

/// Flat mask of a grey image (CV_8UC1, 255 = flat): the mean of |Sobel_x| + |Sobel_y| (3x3,
/// i.e. 8x the grey-level gradient) over a (2 radius + 1)^2 box is below p.flat_max_gradient.
cv::Mat flat_mask(const cv::Mat& grey, int radius, const MonoParams& p);

/// flat_mask in two steps, so that masks of several radii share the gradient: |Sobel_x| +
/// |Sobel_y| of a grey image (CV_32F), and the mask of such a gradient image.
cv::Mat flat_gradient(const cv::Mat& grey);
/// flat_gradient into `out` (reused when it has the size and type already).
void flat_gradient(const cv::Mat& grey, cv::Mat& out);
cv::Mat flat_mask_of_gradient(const cv::Mat& gradient, int radius, const MonoParams& p);
/// The same into `mask`, `mean` its scratch (both reused when they have the size already).
void flat_mask_of_gradient(const cv::Mat& gradient, int radius, const MonoParams& p, cv::Mat& mean,
                           cv::Mat& mask);

/// Scratch images of flat_faces_of_gradients (their headers may share a caller's buffers,
/// which are then written in place where the size fits).
struct FlatScratch {
  cv::Mat mean, prev_mask, cur_mask, labels;
};

/// The flat faces of CUR (8-connected parts of its flat mask of at least p.flat_min_area_px
/// pixels, or of at least half that that enclose a hole of p.flat_min_area_px: a frame's thin
/// flat bars around the background seen through it, whose hull is the frame's; the mask of
/// mean-gradient radius `radius`: the detector takes the faces of p.flat_radius and those of
/// p.thin_flat_radius, on its two branch threads) whose depth a plane sweep finds: for depths z
/// (log-spaced 0.5-40 m, then finer around the best), the pixels of a band of p.silhouette_band_px
/// inside and outside the face's boundary are moved into PREV as points of the plane z = const of
/// CUR's camera (a face seen nearly head-on), and the share of them whose flatness in PREV equals
/// their flatness in CUR is its score. A face is kept when its best score is at least
/// p.silhouette_min_score and exceeds the median score of the sweep by
/// p.silhouette_min_contrast (a boundary whose position the motion does not change, e.g. an
/// edge along the epipolar lines only, has no distinct best depth). Without a distinct best
/// depth for the whole band, the band's 48 px tiles are swept on their own: a face cut by the
/// image border, or slanted, whose edges fit no single depth or along the epipolar lines
/// every depth, takes the depth that most samples of tiles with a distinct depth of their own
/// agree on within T1 (when they hold at least 30 % of the samples of the tiles whose sweep
/// varies at all and a tenth of the band). Bands along the image
/// border are not boundary and are left out. Outline: the convex hull of the face's outer
/// contour (CUR pixels); its points at depth z (CUR camera frame).
std::vector<SilhouetteFace> flat_faces_of_radius(const cv::Mat& prev, const cv::Mat& cur,
                                                 const PinholeCamera& cam,
                                                 const Eigen::Isometry3d& pose_prev,
                                                 const Eigen::Isometry3d& pose_cur, int radius,
                                                 const MonoParams& p);

/// flat_faces_of_radius of the frames' flat_gradient images, in the caller's scratch images.
std::vector<SilhouetteFace> flat_faces_of_gradients(const cv::Mat& prev_gradient,
                                                    const cv::Mat& cur_gradient,
                                                    const PinholeCamera& cam,
                                                    const Eigen::Isometry3d& pose_prev,
                                                    const Eigen::Isometry3d& pose_cur, int radius,
                                                    const MonoParams& p, FlatScratch& scratch);

/// The depth at which a CUR region best matches PREV, and how well.
struct InteriorDepth {
  double depth_m = 0;
  double zncc = 0;
};

/// Interior distance without interior points: a photometric plane sweep of `region` (a CUR
/// polygon, e.g. an outline's shrunk hull): its pixels on a grid (at most 2500) are placed
/// at depths z (log-spaced 0.5-40 m) of CUR's camera, moved into PREV and sampled there
/// (bilinear); the z of the highest zero-mean normalised correlation between the CUR and PREV
/// grey levels is returned when that correlation is at least p.interior_min_zncc and exceeds
/// the sweep's median by p.silhouette_min_contrast, or (a smooth background, whose peak is
/// broad) when it lies beyond p.t1_ratio of `outline_depth_m` (DM; 0: none) and exceeds the
/// best correlation within p.t1_ratio of DM by 0.08. None for a flat region (grey-level sd
/// below p.interior_min_sd), one leaving PREV at every depth, or no distinct best depth. A
/// frame's hole shows what lies behind it: the best depth is the background's. With a ground
/// plane (n, d; d > 0) and DM, pixels whose ray meets the ground within T2 behind DM (or in
/// front of it) are left out: ground just behind a frame's sill, or below a face, cannot tell
/// "seen through" from "concave".
std::optional<InteriorDepth> interior_depth(const cv::Mat& prev, const cv::Mat& cur,
                                            const PinholeCamera& cam,
                                            const Eigen::Isometry3d& pose_prev,
                                            const Eigen::Isometry3d& pose_cur,
                                            const std::vector<cv::Point2f>& region,
                                            double outline_depth_m, const MonoParams& p,
                                            const cv::Vec4d& ground = {});

/// interior_depth in three stages, so that its depths can run on several threads: the
/// samples (interior_samples), the score of each depth index (interior_score, independent of
/// the others), the pick (interior_pick); interior_depth is interior_pick of the scores of
/// indices 0 .. interior_steps() - 1 of interior_samples, none where that is none.
struct InteriorSweep {
  std::vector<float> grey;  ///< the samples' CUR grey levels
  TurnedRays rays;          ///< their rays in PREV's axes
  cv::Vec3d t;              ///< PREV <- CUR translation
  PinholeCamera cam;
};

/// Depths of the interior sweep: index k is 0.5 m (80)^(k / (interior_steps() - 1)).
int interior_steps();

/// The region's samples, none for a region with too few of them or flat.
std::optional<InteriorSweep> interior_samples(const cv::Mat& cur, const PinholeCamera& cam,
                                              const Eigen::Isometry3d& pose_prev,
                                              const Eigen::Isometry3d& pose_cur,
                                              const std::vector<cv::Point2f>& region,
                                              double outline_depth_m, const MonoParams& p,
                                              const cv::Vec4d& ground = {});

/// The correlation at depth index k (-1 where it is undefined or most samples leave PREV);
/// qx, qy are scratch.
double interior_score(const InteriorSweep& s, const cv::Mat& prev, int k, std::vector<float>& qx,
                      std::vector<float>& qy);

/// The depth of the scores of every index (interior_steps() of them) by interior_depth's rule.
std::optional<InteriorDepth> interior_pick(const std::vector<double>& scores,
                                           double outline_depth_m, const MonoParams& p);

}  // namespace uav::mono
