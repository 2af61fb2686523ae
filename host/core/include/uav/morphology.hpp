// Binary / grey-level morphology with a k x k rectangle: erode, dilate, open, close.
#pragma once
#include <opencv2/core.hpp>

#include "uav/runtime.hpp"

namespace uav {

/// Which morphological operation.
enum class MorphOp {
  Erode,   ///< minimum over the window
  Dilate,  ///< maximum over the window
  Open,    ///< erode, then dilate (removes bright specks smaller than the window)
  Close    ///< dilate, then erode (fills dark holes smaller than the window)
};

/// Morphology parameters.
struct MorphParams {
  MorphOp op = MorphOp::Erode;
  int ksize = 3;  ///< side k of the square structuring element, 1..15 (odd or even)
};

/// Grey-level morphology of a u8 image with a k x k rectangle anchored like OpenCV's default
/// (anchor (-1, -1) = (k/2, k/2)): with a = k / 2 (integer division) and b = k - 1 - a,
///
///   erode(x, y)  = min { src(x + i, y + j) : -a <= i, j <= b, (x + i, y + j) inside }
///   dilate(x, y) = max { src(x + i, y + j) : -a <= i, j <= b, (x + i, y + j) inside }
///   open = dilate(erode(src)),  close = erode(dilate(src))   (same window each time)
///
/// Border: pixels outside the image are ignored (OpenCV's default border value for
/// erode / dilate, i.e. +inf for a min and -inf for a max). An ROI is processed as an image
/// of its own: pixels outside it are never read (OpenCV with BORDER_ISOLATED). For odd k the
/// window is centred; for even k it reaches one pixel further up / left than down / right.
/// Computed separably (rows, then columns), which is exact for min and max.
/// `dst` is (re)allocated as CV_8UC1 of src's size and must not alias `src`.
/// Throws Error{InvalidArgument} for an empty image, a type other than CV_8UC1, or k outside
/// 1..15.
void morphology(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const MorphParams& p);

}  // namespace uav
