// The simulated world of `uavision fly --sim COURSE.json` (contracts/course.schema.json): boxes
// in local NED on a ground plane, and the stereo camera on the vehicle body.
#pragma once
#include <Eigen/Geometry>
#include <string>

#include "uav/synth.hpp"

namespace uav::cli {

/// A course ready to render.
struct SimCourse {
  /// The renderer's world is NED re-labelled to its own axes: synth (x, y, z) = (E, D, N), so
  /// the ground z_NED = 0 is its plane y = 0 and there is no back wall.
  synth::SynthScene scene;
  synth::SynthCamera camera;  ///< intrinsics and baseline (pose unused)
  Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();  ///< left camera, FRD
  double noise_sigma = 1.5;
};

/// Reads and checks a course file. Throws Error{Io} naming the file when it cannot be read or
/// parsed, Error{InvalidArgument} naming the file and the field for a bad value.
SimCourse read_course(const std::string& path);

/// The rotation from the camera frame (x right, y down, z forward) to the body frame (FRD) of a
/// camera mounted at roll, pitch, yaw (degrees, applied as R = Rz(yaw) Ry(pitch) Rx(roll) on
/// top of looking along body x: image right = body y, image down = body z).
Eigen::Matrix3d camera_to_body_rotation(double roll_deg, double pitch_deg, double yaw_deg);

/// A pose in NED (camera-to-NED) as the renderer's camera-to-world.
Eigen::Isometry3d ned_to_synth(const Eigen::Isometry3d& camera_to_ned);

}  // namespace uav::cli
