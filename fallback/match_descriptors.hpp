// CPU twin of kernels/match_descriptors.cl, plus the host steps both backends share.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/match.hpp"

namespace uav::fallback {

/// Epipolar line of each query point in the train image, (a, b, c, 0) with a^2 + b^2 = 1, so
/// that |a u + b v + c| is the distance of train pixel (u, v) to it. Computed in double from
/// F * (u, v, 1), then rounded to float; both backends test |a*u + b*v + c| <= max in float.
/// A query point on the epipole (a = b = 0) gives (0, 0, 0) when F x = 0 (every train point is
/// on the line) and (0, 0, +inf) otherwise (no train point is); a non-finite point gives
/// (0, 0, +inf).
std::vector<cv::Vec4f> match_descriptors_lines(const EpipolarFilter& f);

/// KnnMatch of query row `query` from the squared distances both backends produce; the square
/// root is taken here, on the host, for both.
KnnMatch knn_from_squared(int query, int best, int second, float best_d2, float second_d2);

/// Same contract and arithmetic as uav::match_descriptors (see uav/match.hpp) for
/// validated, non-empty `query` and `train`. `simd_baseline`: the SSE2 path even where the CPU
/// has AVX2 (UAV_MATCH_SIMD=baseline, read by the Runtime; same results).
void match_descriptors(const cv::Mat& query, const cv::Mat& train, std::vector<KnnMatch>& out,
                       const MatchParams& p, bool simd_baseline);

}  // namespace uav::fallback
