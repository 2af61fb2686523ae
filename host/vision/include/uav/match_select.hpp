// Host-side selection of descriptor matches (ratio test, mutual check) and two-view geometry
// helpers (Sampson distance, fundamental matrix from known poses).
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/match.hpp"

namespace uav {

/// One accepted correspondence: query row, train row and their L2 descriptor distance.
struct Match {
  int query = -1;
  int train = -1;
  float distance = 0;
};

/// Lowe's ratio test: keeps knn[i] as Match{query, best, best_dist} when
///   best_dist < ratio * second_dist   (strict).
/// A missing second neighbour (second = -1, second_dist = +inf) counts as infinitely far, so a
/// lone candidate is accepted; a query without a best is dropped. Equal distances (duplicated
/// train rows) are rejected. Order of `knn` is kept.
/// Throws Error{InvalidArgument} unless 0 < ratio <= 1.
std::vector<Match> ratio_test(const std::vector<KnnMatch>& knn, float ratio);

/// Keeps the matches a -> b whose train row, matched back b -> a, has the same query row as its
/// best: b_to_a[m.train].best == m.query. b_to_a[k] is the KnnMatch of row k of b (as
/// match_descriptors(rt, b, a, ...) gives). Order of `a_to_b` is kept.
/// Throws Error{InvalidArgument} when a train row is outside b_to_a.
std::vector<Match> mutual_check(const std::vector<Match>& a_to_b,
                                const std::vector<KnnMatch>& b_to_a);

/// First-order geometric error of the correspondence a <-> b under F (x_b^T F x_a = 0), in
/// pixels: sqrt of Sampson's squared error
///   e^2 = (x_b^T F x_a)^2 / ((F x_a)_0^2 + (F x_a)_1^2 + (F^T x_b)_0^2 + (F^T x_b)_1^2),
/// with x = (u, v, 1), computed in double. 0 when the denominator vanishes and the residual is
/// 0, +inf when only the denominator vanishes.
float sampson_distance(const cv::Matx33f& F, cv::Point2f a, cv::Point2f b);

/// Fundamental matrix between two views of one camera (intrinsics K) with camera-to-world
/// poses (R_wc, t_wc): X_world = R_wc * X_cam + t_wc (x right, y down, z forward). The
/// relative motion is R = R_wc_b^T R_wc_a, t = R_wc_b^T (t_wc_a - t_wc_b), E = [t]_x R and
///   F = K^-T E K^-1,   x_b^T F x_a = 0 for pixels x = (u, v, 1),
/// scaled to unit Frobenius norm. Throws Error{InvalidArgument} when K is singular or the two
/// camera centres coincide (no epipolar geometry).
cv::Matx33f fundamental_from_poses(const cv::Matx33d& K, const cv::Matx33d& R_wc_a,
                                   const cv::Vec3d& t_wc_a, const cv::Matx33d& R_wc_b,
                                   const cv::Vec3d& t_wc_b);

}  // namespace uav
