// Mixed pixels of a matched disparity map: at a depth edge, a matcher's window and its
// smoothness term leave a strip of disparities between the nearer and the farther surface's
// (a ramp of small steps is cheaper along an SGM path than one jump). Such a strip lies at no
// surface's depth: in a distance band it becomes a thin obstacle of its own beside the real
// one, split from it by depth.
#pragma once
#include <opencv2/core.hpp>

namespace uav::stereo {

/// The pixels (255 in a CV_8UC1 mask) of `disparity16` (CV_16SC1, x16; values <= invalid are
/// invalid) that lie on a short strip between two depth jumps of opposite sense:
/// walking left and right (up and down) from it, through values within the gap of its own
/// disparity d, a jump of more than the gap comes on both sides, to a nearer surface on one
/// and a farther one on the other, and the strip between the jumps is at most `reach_x`
/// (`reach_y`) pixels wide. The gap is ratio * d,
/// at least half a pixel (finer steps are sub-pixel quantisation). A surface, even a receding
/// one, has no such jumps; the strip beside an edge, as wide as about half the matching
/// window, has them. ratio <= 0: an empty (all 0) mask.
cv::Mat mixed_pixel_mask(const cv::Mat& disparity16, double ratio, int reach_x, int reach_y,
                         short invalid);

}  // namespace uav::stereo
