// SIFT support points of a rectified pair (row-constrained matching), the sparse disparity
// map they give, and the hybrid fill of SAD holes from them.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/runtime.hpp"
#include "uav/sift.hpp"

namespace uav::stereo {

/// One matched SIFT keypoint pair of a rectified rig: left-image position, disparity
/// x_left - x_right (pixels, sub-pixel from the keypoint positions) and keypoint diameter.
struct SupportPoint {
  float x = 0, y = 0;
  float disparity = 0;
  float size = 0;
};

/// SIFT on both rectified images (CV_8UC1), left keypoints matched to right keypoints of the
/// same row: match_descriptors with the rectified-rig fundamental F = [[0,0,0],[0,0,-1],
/// [0,1,0]] (x_r^T F x_l = y_l - y_r) and max_distance 1 px, Lowe's ratio test (`ratio`),
/// then min_disparity < x_l - x_r <= min_disparity + num_disparities.
std::vector<SupportPoint> sift_support_points(Runtime& rt, const cv::Mat& left,
                                              const cv::Mat& right, int min_disparity,
                                              int num_disparities, const SiftParams& sp,
                                              float ratio);

/// Sparse disparity map (CV_16SC1 x16, `invalid` elsewhere): each support point becomes a disc
/// of radius max(min_radius_px, size / 2) filled with its disparity (nearer points win where
/// discs overlap), so the dense band-mask chain can group the sparse points.
cv::Mat sparse_disparity16(const std::vector<SupportPoint>& pts, cv::Size size, short invalid,
                           float min_radius_px);

/// Low-texture pixels of a grey image (CV_8UC1): the mean over a k x k window (box_filter,
/// border replicate) of g = min(255, |I(x+1,y) - I(x-1,y)| + |I(x,y+1) - I(x,y-1)|) (borders
/// replicated) is below `threshold` grey levels. CV_8UC1 255 = low texture.
cv::Mat low_texture_mask(Runtime& rt, const cv::Mat& grey, int ksize, int threshold);

/// Hybrid fill. For each 8-connected region of pixels where `disparity16` < min_disparity * 16
/// (SAD holes: occlusion, texture, uniqueness failures) or `unreliable` is set (low texture,
/// where SAD's speckled answers are not trusted; may be empty): the support points inside the
/// region's bounding box grown by `margin_px` are fitted with one plane d = a x + b y + c (RANSAC
/// over triples, inlier |residual| <= `max_residual_px`, then least squares on the inliers). When
/// at least 3 inliers (and at least `min_inlier_fraction` of the points) agree, the region's
/// pixels inside the convex hull of the inliers (grown by margin_px) get the plane's
/// disparity (x16) if it lies in the searched range. Valid SAD pixels outside `unreliable`
/// are never changed; region pixels the fill does not reach keep their SAD value.
/// Returns the number of pixels filled.
int fill_holes_from_support(cv::Mat& disparity16, const cv::Mat& unreliable,
                            const std::vector<SupportPoint>& pts, int min_disparity,
                            int num_disparities, int margin_px, float max_residual_px,
                            double min_inlier_fraction);

}  // namespace uav::stereo
