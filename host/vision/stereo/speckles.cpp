// remove_speckles: cv::filterSpeckles on the x16 disparity, with uavision's invalid value.
#include "stereo/speckles.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>

namespace uav::stereo {

int auto_speckle_px(cv::Size size) {
  return std::max(20, int(size.area() / 8000));
}

void remove_speckles(cv::Mat& disparity16, int max_px, short invalid) {
  CV_Assert(disparity16.type() == CV_16SC1);
  if (max_px <= 0 || disparity16.empty()) return;
  // filterSpeckles treats only newVal as invalid: map every invalid value onto it first.
  disparity16.setTo(invalid, disparity16 < invalid);
  cv::filterSpeckles(disparity16, invalid, max_px, 16);
}

}  // namespace uav::stereo
