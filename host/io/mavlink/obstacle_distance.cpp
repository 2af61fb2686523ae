// obstacle_distance_from_depth / _from_points: back-project, then accumulate into sectors.
#include "uav/obstacle_distance.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mavlink/obstacle_sectors.hpp"
#include "ops/validate.hpp"
#include "uav/error.hpp"

namespace uav {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void require_positive(const char* op, const char* arg, double v) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream s;
    s << op << ": " << arg << " = " << v << " must be finite and > 0";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
}

void require_finite(const char* op, const char* arg, double v) {
  if (!std::isfinite(v))
    throw Error(ErrorCode::InvalidArgument, std::string(op) + ": " + arg + " must be finite");
}

}  // namespace

ObstacleDistance obstacle_distance_from_depth(const cv::Mat& depth, double fx, double fy, double cx,
                                              double cy, const ObstacleDistanceParams& p) {
  const char* op = "obstacle_distance_from_depth";
  ops::require_image(op, "depth", depth, {CV_32FC1});
  require_positive(op, "fx", fx);
  require_positive(op, "fy", fy);
  require_finite(op, "cx", cx);
  require_finite(op, "cy", cy);
  const cv::Range cols =
      p.view_columns == cv::Range::all() ? cv::Range(0, depth.cols) : p.view_columns;
  if (cols.start < 0 || cols.end > depth.cols || cols.start >= cols.end) {
    std::ostringstream s;
    s << op << ": view_columns [" << cols.start << ", " << cols.end
      << ") must be a non-empty range inside the depth map's " << depth.cols << " columns";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
  const double left = std::atan((cols.start - 0.5 - cx) / fx) * kRadToDeg;
  const double right = std::atan((cols.end - 0.5 - cx) / fx) * kRadToDeg;
  detail::SectorAccumulator acc(detail::fan_layout(op, left, right, p), p);

  std::vector<double> ray_x(depth.cols);
  for (int u = 0; u < depth.cols; ++u) ray_x[u] = (u - cx) / fx;
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    const double ray_y = (v - cy) / fy;
    for (int u = cols.start; u < cols.end; ++u) {
      const double z = row[u];
      if (!(z > 0) || !std::isfinite(z)) continue;
      acc.add_camera_point(ray_x[u] * z, ray_y * z, z);
    }
  }
  return acc.finish();
}

ObstacleDistance obstacle_distance_from_points(const std::vector<cv::Point3f>& points_camera,
                                               double horizontal_fov_deg,
                                               const ObstacleDistanceParams& p) {
  const char* op = "obstacle_distance_from_points";
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg <= 360)) {
    std::ostringstream s;
    s << op << ": horizontal_fov_deg = " << horizontal_fov_deg << " must be in (0, 360]";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
  detail::SectorAccumulator acc(
      detail::fan_layout(op, -horizontal_fov_deg / 2, horizontal_fov_deg / 2, p), p);
  for (const cv::Point3f& q : points_camera)
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z))
      acc.add_camera_point(q.x, q.y, q.z);
  return acc.finish();
}

}  // namespace uav
