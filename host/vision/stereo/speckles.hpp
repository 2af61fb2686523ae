// Speckle removal on a x16 disparity map: small connected patches are block-matching mismatches.
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

/// The automatic speckle size of a W x H image: max(20, W H / 8000) pixels (38 at 640x480).
int auto_speckle_px(cv::Size size);

/// Invalidates (sets to `invalid`) every connected region of valid pixels of `disparity16`
/// (CV_16SC1, x16; values <= invalid are invalid) with fewer than `max_px` pixels, where
/// 4-neighbours belong to one region when their disparities differ by at most 1 px (16).
/// max_px <= 0 does nothing. Uses cv::filterSpeckles (connected components).
void remove_speckles(cv::Mat& disparity16, int max_px, short invalid);

}  // namespace uav::stereo
