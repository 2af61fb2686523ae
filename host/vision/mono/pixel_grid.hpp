// Candidate neighbours of image points by a grid: the O(n^2) pair loops of the merge's
// clustering only need the pairs of points within a few pixels of each other.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::mono {

/// For each point i, the points j != i whose cell of a grid of side `radius` px (> 0) is i's
/// or one of its 8 neighbours, ascending: a superset of the points within `radius` px of i
/// (with a margin for rounding: the cells are one pixel larger). Points with a non-finite
/// coordinate have no candidates and are nobody's.
std::vector<std::vector<int>> grid_candidates(const std::vector<cv::Point2f>& px, double radius);

}  // namespace uav::mono
