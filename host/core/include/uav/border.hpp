// Border rules shared by the image operations: how pixels outside the image are read.
#pragma once

namespace uav {

/// How an operation reads a pixel at p outside [0, n) along one axis (rows and columns alike).
/// An ROI counts as an image of its own: pixels outside it are never read (as OpenCV does with
/// BORDER_ISOLATED).
enum class Border {
  Replicate,   ///< aaa|abcd|ddd: p -> clamp(p, 0, n - 1) (cv::BORDER_REPLICATE)
  Reflect101,  ///< dcb|abcd|cba: mirror about the edge pixels, repeated as often as needed
               ///< (cv::BORDER_REFLECT_101); n = 1 gives 0
};

}  // namespace uav
