// An experiment on where the matcher's obstacle loss lies: the matcher's disparity with the
// pixels near a ground-truth depth discontinuity replaced by the rendered disparity, or made
// invalid, so that the pipeline's recall on it bounds what a perfect edge would give.
#pragma once
#include <opencv2/core.hpp>

namespace uav::bench {

/// CV_8UC1, 255 within `k` px (Chebyshev) of a depth discontinuity of `true_disparity`
/// (SynthStereo::disparity, pixels, <= 0 = none): 4-neighbours whose disparities differ by at
/// least 1 px and by more than 4 % (the depth oracle's continuity), or where one is invalid.
cv::Mat discontinuity_band(const cv::Mat& true_disparity, int k);

/// `matched16` (CV_16SC1 x16) with the pixels of `band` taken from `truth16`, or set to
/// invalid (-16) when `invalid`.
cv::Mat mix_at_band(const cv::Mat& matched16, const cv::Mat& truth16, const cv::Mat& band,
                    bool invalid);

/// `matched16` with each pixel of `band` set to the smallest valid disparity of `matched16`
/// within `reach` px along its row: the farther side's disparity, where the band is known.
cv::Mat farther_at_band(const cv::Mat& matched16, const cv::Mat& band, int reach);

}  // namespace uav::bench
