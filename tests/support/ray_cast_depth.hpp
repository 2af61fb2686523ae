// Ray-cast depth maps of simple scenes (planes, vertical poles) for obstacle-fan tests.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::testkit {

/// Pinhole intrinsics in pixels.
struct Pinhole {
  int width = 640, height = 480;
  double fx = 400, fy = 400, cx = 319.5, cy = 239.5;
};

/// A scene in the camera frame (x right, y down, z forward, metres): infinite planes
/// n . X + d = 0 and vertical poles (cylinders along y). Rendering keeps the nearest hit.
class SyntheticScene {
 public:
  SyntheticScene& plane(cv::Vec3d normal, double d);
  /// A vertical pole of radius `radius` around (x, z), spanning y in [y_top, y_bottom].
  SyntheticScene& pole(double x, double z, double radius, double y_top = -1e9,
                       double y_bottom = 1e9);
  /// Depth (z) of the nearest surface along each pixel's ray; 0 where nothing is hit.
  cv::Mat render(const Pinhole& cam) const;

 private:
  struct Plane {
    cv::Vec3d n;
    double d;
  };
  struct Pole {
    double x, z, r, y_top, y_bottom;
  };
  std::vector<Plane> planes_;
  std::vector<Pole> poles_;
};

}  // namespace uav::testkit
