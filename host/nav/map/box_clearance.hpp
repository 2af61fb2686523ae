// Exact clearance to a union of grid squares: distance transform and segment/point distances.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::map_detail {

/// Stands for "no obstacle" in box_distance_transform's output (cells).
constexpr float kFarCells = 1e18f;

/// For every cell of `mask` (CV_8UC1, non-zero = obstacle), the exact Euclidean distance in
/// cells from its centre to the union of the closed unit squares of the obstacle cells
/// (0 on obstacles, 0.5 next to one, sqrt(0.5) diagonally); kFarCells when there is none.
/// Separable: squared distance to square (i, j) is f(x - i) + f(y - j) with
/// f(k) = max(0, |k| - 1/2)^2, so a column pass gives the vertical term h and a row pass takes
/// min_i f(x - i) + h(i). For i < x, f(x - i) = (x - 1/2 - i)^2, for i > x, (x + 1/2 - i)^2,
/// and each of these overestimates f on the other side, so the row term is
/// min(h(x), E(x - 1/2), E(x + 1/2)) with E(y) = min_i (y - i)^2 + h(i) the lower envelope of
/// parabolas, built once per row and read at the half-integers. O(cells). `dist` is CV_32FC1.
/// `scratch` holds the working buffers, kept by a caller that runs it every frame.
struct DistanceScratch;
void box_distance_transform(const cv::Mat& mask, cv::Mat& dist, DistanceScratch& scratch);

/// Working buffers of box_distance_transform (they grow to the largest mask once).
struct DistanceScratch {
  std::vector<int> above, below, run, v;
  std::vector<double> h, e, z, inv2;
};

/// Squared distance from point (px, py) to the square [c, c + 1] x [r, r + 1].
inline double point_square_dist2(double px, double py, int c, int r) {
  const double dx = px < c ? c - px : (px > c + 1 ? px - c - 1 : 0);
  const double dy = py < r ? r - py : (py > r + 1 ? py - r - 1 : 0);
  return dx * dx + dy * dy;
}

/// Squared distance between segment p-q and the square [c, c + 1] x [r, r + 1] (0 when they
/// touch).
double segment_square_dist2(cv::Point2d p, cv::Point2d q, int c, int r);

}  // namespace uav::map_detail
