// The ground plane in a camera frame, shared by the stereo pipeline and the MAVLink fan.
#pragma once
#include <opencv2/core.hpp>

namespace uav {

/// n . X + d = 0 in the camera frame (x right, y down, z forward); n unit and pointing up
/// (towards -y), so n . X + d is a point's height above the ground and d the camera height.
struct GroundPlane {
  cv::Vec3d normal{0, -1, 0};
  double d = 0;     ///< metres
  int inliers = 0;  ///< points that supported the fit (0 when given, not fitted)
};

}  // namespace uav
