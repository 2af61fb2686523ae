// next_waypoint: carrot on the path, projected into the camera, kept or steered into a free region.
#include "uav/next_waypoint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav/error.hpp"

namespace uav {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void bad(const char* what) {
  throw Error(ErrorCode::InvalidArgument, std::string("next_waypoint: ") + what);
}

Eigen::Vector3d eig(const cv::Vec3d& v) {
  return {v[0], v[1], v[2]};
}
cv::Vec3d vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

/// The point `ahead` metres along the polyline past its point nearest to `x`.
Eigen::Vector3d carrot(const std::vector<cv::Vec3d>& path, const Eigen::Vector3d& x, double ahead) {
  std::size_t seg = 0;
  double seg_t = 0, best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d a = eig(path[k]), d = eig(path[k + 1]) - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double e = (a + t * d - x).squaredNorm();
    if (e < best) {
      best = e;
      seg = k;
      seg_t = t;
    }
  }
  if (path.size() == 1) return eig(path[0]);
  double left = ahead;
  for (std::size_t k = seg; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d a = eig(path[k]), d = eig(path[k + 1]) - a;
    const double t0 = k == seg ? seg_t : 0.0;
    const double rest = (1 - t0) * d.norm();
    if (rest >= left) return a + (t0 + left / d.norm()) * d;
    left -= rest;
  }
  return eig(path.back());
}

}  // namespace

const char* to_string(WaypointStatus s) noexcept {
  switch (s) {
    case WaypointStatus::InFreeRegion:
      return "in_free_region";
    case WaypointStatus::Redirected:
      return "redirected";
    case WaypointStatus::OutOfView:
      return "out_of_view";
    case WaypointStatus::NoFreeRegion:
      return "no_free_region";
  }
  return "unknown";
}

NextWaypoint next_waypoint(const std::vector<cv::Vec3d>& path_world,
                           const Eigen::Isometry3d& camera_to_world, const cv::Matx33d& k,
                           const std::vector<FreeImageRegion>& regions,
                           const NextWaypointParams& params) {
  if (path_world.empty()) bad("path_world must not be empty");
  if (!camera_to_world.matrix().allFinite()) bad("camera_to_world must be finite");
  if (!(k(0, 0) > 0) || !(k(1, 1) > 0)) bad("camera_matrix must have positive focal lengths");
  if (!(params.lookahead_m > 0)) bad("lookahead_m must be > 0");
  for (const FreeImageRegion& r : regions)
    if (!(r.distance_m > 0)) bad("every region's distance_m must be > 0");

  NextWaypoint out;
  const Eigen::Vector3d cam = camera_to_world.translation();
  const Eigen::Vector3d target = carrot(path_world, cam, params.lookahead_m);
  out.carrot_world = vec(target);
  out.waypoint_world = vec(target);
  const Eigen::Vector3d pc = camera_to_world.inverse() * target;
  if (!(pc.z() > 1e-6)) {
    out.status = WaypointStatus::OutOfView;
    return out;
  }
  const double u = k(0, 0) * pc.x() / pc.z() + k(0, 1) * pc.y() / pc.z() + k(0, 2);
  const double v = k(1, 1) * pc.y() / pc.z() + k(1, 2);
  double reach = 0;
  for (const FreeImageRegion& r : regions) reach = std::max(reach, r.distance_m);
  const double need = std::min(pc.z(), reach);
  auto ray = [&](cv::Point2d px) {
    const double y = (px.y - k(1, 2)) / k(1, 1);
    const double x = (px.x - k(0, 2) - k(0, 1) * y) / k(0, 0);
    return Eigen::Vector3d(x, y, 1.0);
  };
  const Eigen::Vector3d dir = pc.normalized();
  double best_angle = 4;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const FreeImageRegion& r = regions[i];
    if (r.distance_m < need) continue;
    const cv::Rect2d& b = r.bbox_px;
    if (u >= b.x && u <= b.x + b.width && v >= b.y && v <= b.y + b.height) {
      out.status = WaypointStatus::InFreeRegion;
      out.region = static_cast<int>(i);
      return out;
    }
    const double angle = std::acos(std::clamp(ray(r.center_px).normalized().dot(dir), -1.0, 1.0));
    if (angle < best_angle) {
      best_angle = angle;
      out.region = static_cast<int>(i);
    }
  }
  if (out.region < 0) {
    out.status = WaypointStatus::NoFreeRegion;
    out.waypoint_world = vec(cam);
    return out;
  }
  const FreeImageRegion& r = regions[out.region];
  const Eigen::Vector3d aim = ray(r.center_px) * std::min(r.distance_m, pc.z());
  out.status = WaypointStatus::Redirected;
  out.waypoint_world = vec(camera_to_world * aim);
  out.turn_deg = best_angle * 180.0 / kPi;
  return out;
}

}  // namespace uav
