// Validated calibration fields shared by the calibration and pose readers (internal): camera
// matrices, distortion vectors, rotations, baselines, image sizes and EuRoC/ASL sensor.yaml.
#pragma once
#include <Eigen/Geometry>
#include <string>

#include "calibration/field_reader.hpp"
#include "uav/calibration.hpp"

namespace uav::io_detail {

/// A 3x3 camera matrix: fx, fy > 0, last row 0 0 1.
cv::Matx33d read_camera_matrix(const FieldReader& r, const std::string& field);
/// A distortion vector as 1xN (N in 0, 4, 5, 8, 12, 14); absent field -> empty.
cv::Mat read_distortion(const FieldReader& r, const std::string& field);
/// image_width / image_height (both or neither; positive); 0x0 when absent.
cv::Size read_image_size(const FieldReader& r);
/// A 3x3 rotation (orthonormal within 1e-4, det +1).
cv::Matx33d read_rotation(const FieldReader& r, const std::string& field);
/// Left-to-right translation in metres: 0 < |T| <= 5 and the right camera to the right.
cv::Vec3d read_stereo_translation(const FieldReader& r, const std::string& field);
/// The same checks on a computed translation, reported against `field`.
cv::Vec3d check_stereo_translation(const FieldReader& r, const std::string& field,
                                   const cv::Vec3d& T);
/// A baseline value in metres, 0 < b <= 5.
double check_baseline(const FieldReader& r, const std::string& field, double b);

/// True when the file has the fields of an EuRoC/ASL camera sensor.yaml.
bool is_euroc_sensor(const FieldReader& r);
/// T_BS (sensor to body) of an EuRoC sensor.yaml: a rigid 4x4 transform.
Eigen::Isometry3d read_T_BS(const FieldReader& r);
/// A rigid 4x4 transform (row-major, last row 0 0 0 1) in `field`.
Eigen::Isometry3d read_rigid(const FieldReader& r, const std::string& field);
/// The optional distortion_model field of the OpenCV forms: radtan (default) or equidistant.
LensModel read_lens_model(const FieldReader& r);
/// True when the file has the cam0 and cam1 maps of a Kalibr camchain.yaml.
bool is_kalibr_camchain(const FieldReader& r);
/// The intrinsics of an EuRoC camera sensor.yaml or of one camera of a Kalibr camchain
/// (pinhole; radtan, equidistant or none).
CameraIntrinsics read_euroc_intrinsics(const FieldReader& r);

}  // namespace uav::io_detail
