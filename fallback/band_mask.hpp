// CPU twin of kernels/band_mask.cl.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/band_mask.hpp"

namespace uav::fallback {

/// The window extents and the count threshold both backends derive from BandMaskParams:
/// box radius r, count threshold cmin (see band_mask_count_threshold), erosion window
/// -ea..eb and dilation window -da..db (a = k / 2, b = k - 1 - a, as in morphology).
struct BandMaskShape {
  int r, cmin, ea, eb, da, db;
};
BandMaskShape band_mask_shape(const BandMaskParams& p);

/// Smallest count c in 0..k^2 of in-band (255) pixels in a k x k window whose box mean,
/// rounded as box_filter rounds u8 (floor(float(255 c) * (1 / k^2) + 0.5)), is >= thr;
/// k^2 + 1 when no count reaches it.
int band_mask_count_threshold(int k, int thr);

/// Same contract and results as uav::band_masks (uav/band_mask.hpp), band by band
/// through the kernel's stages (rows, erode, dilate) streamed over rows; `masks` holds one
/// CV_8UC1 image of depth's size per band, allocated by the caller.
void band_masks(const cv::Mat& depth, const std::vector<float>& max_distances_m,
                std::vector<cv::Mat>& masks, const BandMaskParams& p);

}  // namespace uav::fallback
