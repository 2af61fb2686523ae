// Brute-force two-nearest-neighbour matching of float descriptors (MOPS, SIFT), optionally
// restricted to candidates near the epipolar line.
#pragma once
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "uav/runtime.hpp"

namespace uav {

/// The two nearest train descriptors of one query descriptor. Distances are L2 (not squared),
/// in descriptor units; a missing neighbour has index -1 and distance +infinity.
struct KnnMatch {
  int query = -1;                ///< query row
  int best = -1;                 ///< train row of the nearest candidate, -1 when none
  int second = -1;               ///< train row of the second nearest, -1 when none
  float best_dist = INFINITY;    ///< ||query - train[best]||
  float second_dist = INFINITY;  ///< ||query - train[second]||
};

/// Epipolar constraint between the query image and the train image, in pixels.
/// `F` maps a query point to its epipolar line in the train image: x_train^T F x_query = 0
/// with x = (u, v, 1). A train row j is a candidate for query row i only when train_points[j]
/// lies within max_distance_px of the line F * (query_points[i], 1). Points that are not finite
/// are never matched.
struct EpipolarFilter {
  cv::Matx33f F;                          ///< fundamental matrix, x_train^T F x_query = 0
  std::vector<cv::Point2f> query_points;  ///< pixel position of each query row
  std::vector<cv::Point2f> train_points;  ///< pixel position of each train row
  float max_distance_px = 2.0f;           ///< largest point-to-line distance, pixels, >= 0
};

/// Matching parameters.
struct MatchParams {
  /// When set, only train points within max_distance_px of the query's epipolar line are
  /// candidates (see EpipolarFilter). Not owned; must outlive the call.
  const EpipolarFilter* epipolar = nullptr;
};

/// For every query row, the two train rows nearest in L2 (a brute-force search, the same
/// answer as cv::BFMatcher(NORM_L2).knnMatch with k = 2).
///
///   d2(i, j) = sum_{d=0..D-1} (query(i, d) - train(j, d))^2,   dist = sqrt(d2)
///
/// The squared sum is accumulated in single precision with d ascending, on both backends, and
/// the square root taken on the host, so both backends give the same indices and distances
/// within 1e-5 relative (bit-identical in practice).
/// Ties: train rows are visited in ascending order and a candidate replaces the best (or the
/// second) only when strictly nearer, so among equal distances the lower train row wins.
/// `out` receives one KnnMatch per query row (query = row); best = -1 when there is no
/// candidate (empty `train`, or the epipolar filter excludes every row), second = -1 when there
/// is only one. An empty `query` gives an empty `out`.
///
/// query: Nq x D, train: Nt x D, both CV_32FC1 with finite values, any D >= 1 (MOPS: 64,
/// SIFT: 128); any row stride.
/// Throws Error{InvalidArgument} for another type, different D, non-finite values, or an
/// epipolar filter whose point counts differ from the row counts, whose F is not finite or
/// whose max_distance_px is negative or not finite.
/// OpenCL: GPUs keep tiles of train rows in local memory; CPU devices (PoCL) give each
/// work-item a vector of queries. UAV_MATCH_VARIANT=tiled|vector overrides the choice (tests).
/// Fallback: SSE2, or AVX2 (without FMA, same roundings) where the CPU has it;
/// UAV_MATCH_SIMD=baseline forces SSE2 (tests).
void match_descriptors(Runtime& rt, const cv::Mat& query, const cv::Mat& train,
                       std::vector<KnnMatch>& out, const MatchParams& p = {});

}  // namespace uav
