// Obstacle masks of a depth map per distance band (the DJI Guidance stereo method), fused.
#pragma once
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "uav/runtime.hpp"

namespace uav {

/// Cleaning of the raw "closer than t" mask.
struct BandMaskParams {
  int mean_ksize = 5;                 ///< box mean window side, odd 1..31 (1: no smoothing)
  std::uint8_t mean_threshold = 128;  ///< keep pixels whose box mean is >= this grey level
  int erode_ksize = 3;                ///< erosion square side 1..15 (1: no erosion)
  int dilate_ksize = 3;               ///< dilation square side 1..15 (1: no dilation)
};

/// One mask per distance band t (metres) of a depth map (z along the optical axis, metres;
/// 0 or anything not > 0 = invalid):
///
///   m0 = 255 where 0 < z < t, else 0     threshold, ThresholdMode::ValidCloser
///   m1 = box mean of m0, k = mean_ksize   box_filter (border replicate, u8 rounding)
///   m2 = 255 where m1 >= mean_threshold   threshold, Binary at mean_threshold - 0.5
///   m3 = erode(m2, erode_ksize)            morphology (outside the image ignored)
///   mask = dilate(m3, dilate_ksize)        morphology
///
/// The result is identical to calling those operations in sequence (the tests check it), but
/// computed in two fused stages, all bands at once: (1) in-band counts along rows, column
/// sums, the mean test and the vertical half of the erosion; (2) the horizontal half of the
/// erosion, then the dilation. The mean test is done on the in-band count c of the window:
/// the smallest c whose rounded mean floor(255 c / k^2 + 0.5) reaches mean_threshold.
/// OpenCL: one upload of `depth`, one launch of each stage (per 8 bands for the first), one
/// download per mask.
/// Exactness across devices: the band test 0 < z < t is one comparison of float bit patterns
/// (exact on every device, see kernels/band_mask.cl), the mean test an integer comparison of
/// counts against cmin computed once on the host, and morphology is integer min/max, so the
/// masks are identical on every backend when `depth` is; disparity_to_depth makes it so by
/// dividing correctly rounded everywhere (see uav/depth.hpp).
/// `depth` CV_32FC1 (an ROI is processed as an image of its own); `masks` gets one CV_8UC1
/// image of depth's size per band, in the order of `max_distances_m` (existing images of the
/// right size and type are reused; they must not overlap each other or `depth`).
/// Throws Error{InvalidArgument} for an empty depth or another type, no bands, a band that is
/// not finite and > 0, or a window size out of range (mean_ksize even).
void band_masks(Runtime& rt, const cv::Mat& depth, const std::vector<float>& max_distances_m,
                std::vector<cv::Mat>& masks, const BandMaskParams& p);

/// band_masks for a single band t = max_distance_m.
void band_mask(Runtime& rt, const cv::Mat& depth, float max_distance_m, cv::Mat& mask,
               const BandMaskParams& p);

}  // namespace uav
