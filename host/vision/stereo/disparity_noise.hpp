// The disparity noise of one frame, measured on the matcher's own output: the spread of the
// second differences along rows over smooth, valid pixel triplets `spacing` apart.
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

/// Robust disparity noise of a CV_16SC1 x16 disparity (values <= 0 invalid), pixels.
///
/// For valid pixels d(x - k), d(x), d(x + k) of a row (k = `spacing_px`) within 1 px of each
/// other (no depth edge), the second difference s = d(x-k) - 2 d(x) + d(x+k) is zero on any
/// plane (a plane's disparity is linear in x and y), and for independent noise of sigma per
/// pixel var(s) = 6 sigma^2. So sigma = 1.4826 median|s| / sqrt(6) (the median absolute
/// deviation: robust to the mismatches that depth edges and weak texture leave). The spacing
/// keeps the three samples apart by more than the matcher's window, whose aggregation
/// correlates neighbours' noise. Every `row_step`-th row is used. Curved surfaces add to s, so
/// this is an upper estimate of the noise on smooth scenes; what it follows reliably is how
/// noisy one frame is against another of the same rig (compression, sensor noise). Up to
/// about 0.4 px of noise; beyond, the 1 px gate cuts the tails (0.6 px reads 0.42). NaN when
/// fewer than `min_samples` triplets qualify.
double disparity_noise_px(const cv::Mat& disparity16, int spacing_px = 8, int row_step = 2,
                          int min_samples = 500);

}  // namespace uav::stereo
