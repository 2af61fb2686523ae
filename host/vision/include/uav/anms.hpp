// Adaptive non-maximal suppression (Brown, Szeliski & Winder 2005): spatially spread corners.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav {

/// Selects up to `keep` of the points `pts` (any frame, e.g. pixels) with strengths
/// `strength` by their suppression radius
///
///   r_i = min { |x_i - x_j| : f_i < c_robust * f_j },   +infinity when no j qualifies,
///
/// the distance to the nearest sufficiently stronger point, and keeping the largest radii.
/// Returns indices into `pts`, by radius descending; equal radii by strength descending, then
/// index ascending (deterministic). Exact (no approximation): a uniform grid, points entered
/// from the strongest down, nearest-neighbour rings; about O(n log n) for spread-out points.
/// Throws Error{InvalidArgument} when the sizes differ, keep < 0, a strength is not finite or
/// c_robust is outside (0, 1].
std::vector<int> anms(const std::vector<cv::Point2f>& pts, const std::vector<float>& strength,
                      int keep, double c_robust);

}  // namespace uav
