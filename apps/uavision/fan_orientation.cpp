// orient_fan: the level frame of a camera and its heading relative to the vehicle's front.
#include "fan_orientation.hpp"

#include <cmath>

namespace uav::cli {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

Eigen::Vector3d horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& down) {
  return v - v.dot(down) * down;
}

cv::Matx33d to_cv(const Eigen::Matrix3d& m) {
  cv::Matx33d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}

}  // namespace

void orient_fan(ObstacleDistanceParams& p, const Eigen::Matrix3d& camera_to_world,
                const Eigen::Matrix3d& body_to_world, const Eigen::Vector3d& down_world) {
  const Eigen::Vector3d down = down_world.normalized();
  const Eigen::Vector3d body_front = horizontal(body_to_world.col(0), down);
  Eigen::Vector3d f = horizontal(camera_to_world.col(2), down);
  if (f.norm() < 1e-3) f = body_front;
  if (f.norm() < 1e-9) f = down.unitOrthogonal();
  f.normalize();
  Eigen::Matrix3d level_to_world;
  level_to_world.col(0) = down.cross(f);
  level_to_world.col(1) = down;
  level_to_world.col(2) = f;
  p.camera_to_level = to_cv(level_to_world.transpose() * camera_to_world);
  p.azimuth_offset_deg =
      body_front.norm() < 1e-3
          ? 0.0
          : std::atan2(down.dot(body_front.cross(f)), body_front.dot(f)) * kRadToDeg;
}

cv::Vec3d up_in_camera(const Eigen::Matrix3d& camera_to_world, const Eigen::Vector3d& down_world) {
  const Eigen::Vector3d up = -(camera_to_world.transpose() * down_world.normalized());
  return cv::Vec3d(up.x(), up.y(), up.z());
}

std::uint64_t to_usec(double seconds) {
  return std::isfinite(seconds) && seconds > 0 ? std::uint64_t(std::llround(seconds * 1e6)) : 0;
}

}  // namespace uav::cli
