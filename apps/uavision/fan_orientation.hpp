// What a camera's pose decides for its frame: the obstacle fan's layout (levelled by the
// vehicle's roll and pitch, azimuths relative to the vehicle's front) and the up direction the
// ground fit expects (shared by fly, sequence and stereo).
#pragma once
#include <Eigen/Geometry>
#include <cstdint>

#include "uav/obstacle_distance.hpp"

namespace uav::cli {

/// Sets p.camera_to_level and p.azimuth_offset_deg for a camera at `camera_to_world` on a body
/// at `body_to_world` (rotations into a world whose unit down direction is `down_world`; NED:
/// (0, 0, 1)).
///
/// Level frame: z = the camera's optical axis projected on the horizontal plane (the body's x
/// projected when the camera looks straight down or up), y = down, x = y cross z; camera_to_level
/// is the rotation from the camera frame into it. The azimuth offset is the heading of that z
/// relative to the body's x projected likewise, degrees, positive clockwise seen from above
/// (0 when the body's x is vertical). Without a mount (body = camera) the offset is 0.
void orient_fan(ObstacleDistanceParams& p, const Eigen::Matrix3d& camera_to_world,
                const Eigen::Matrix3d& body_to_world, const Eigen::Vector3d& down_world);

/// The world's up (-down_world) in the frame of a camera at `camera_to_world`, for
/// StereoObstacleDetector::set_expected_up.
cv::Vec3d up_in_camera(const Eigen::Matrix3d& camera_to_world, const Eigen::Vector3d& down_world);

/// Microseconds of `seconds` for a MAVLink time_usec (0 for negative or non-finite times).
std::uint64_t to_usec(double seconds);

}  // namespace uav::cli
