// read_stereo_calibration / read_camera_intrinsics: detect the file's form from its fields
// (OpenCV K1 D1 K2 D2 R T, EuRoC sensor.yaml pair, rectified fx cx cy baseline) and validate.
#include <Eigen/Geometry>

#include "calibration/calibration_fields.hpp"
#include "uav/calibration.hpp"

namespace uav {

using io_detail::FieldReader;

namespace {

// The fx [fy] cx cy form shared by the rectified stereo and the mono readers.
CameraIntrinsics read_fx_cx_cy(const FieldReader& r) {
  const double fx = r.real("fx");
  const double fy = r.optional_real("fy").value_or(fx);
  if (!(fx > 0)) r.fail("fx", "focal length must be > 0, got " + std::to_string(fx));
  if (!(fy > 0)) r.fail("fy", "focal length must be > 0, got " + std::to_string(fy));
  CameraIntrinsics c;
  c.K = cv::Matx33d(fx, 0, r.real("cx"), 0, fy, r.real("cy"), 0, 0, 1);
  c.image_size = io_detail::read_image_size(r);
  return c;
}

StereoCalibration read_rectified(const FieldReader& r) {
  StereoCalibration c;
  c.left = read_fx_cx_cy(r);
  c.right = c.left;
  c.T = cv::Vec3d(-io_detail::check_baseline(r, "baseline", r.real("baseline")), 0, 0);
  c.rectified = true;
  c.source = r.path();
  return c;
}

StereoCalibration read_opencv_stereo(const FieldReader& r) {
  StereoCalibration c;
  const std::string k1 = r.has("K1") ? "K1" : "M1";
  const std::string k2 = r.has("K2") || !r.has("M2") ? "K2" : "M2";
  c.left.K = io_detail::read_camera_matrix(r, k1);
  c.right.K = io_detail::read_camera_matrix(r, k2);
  if (!r.has("D1")) r.fail("D1", "missing (give an empty list [] for no distortion)");
  if (!r.has("D2")) r.fail("D2", "missing (give an empty list [] for no distortion)");
  c.left.D = io_detail::read_distortion(r, "D1");
  c.right.D = io_detail::read_distortion(r, "D2");
  c.left.image_size = c.right.image_size = io_detail::read_image_size(r);
  // Optional: "equidistant" for fisheye rigs (cv::fisheye::stereoCalibrate output), D1 and D2
  // then k1 k2 k3 k4.
  c.left.model = c.right.model = io_detail::read_lens_model(r);
  c.R = io_detail::read_rotation(r, "R");
  c.T = io_detail::read_stereo_translation(r, "T");
  c.source = r.path();
  return c;
}

StereoCalibration read_euroc_pair(const FieldReader& l, const FieldReader& r) {
  StereoCalibration c;
  c.left = io_detail::read_euroc_intrinsics(l);
  c.right = io_detail::read_euroc_intrinsics(r);
  if (c.left.image_size != c.right.image_size)
    r.fail("resolution", "differs from the left camera's (" +
                             std::to_string(c.left.image_size.width) + "x" +
                             std::to_string(c.left.image_size.height) + ")");
  const Eigen::Isometry3d T_BS0 = io_detail::read_T_BS(l);
  const Eigen::Isometry3d T_BS1 = io_detail::read_T_BS(r);
  const Eigen::Isometry3d T_C1C0 = T_BS1.inverse() * T_BS0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) c.R(y, x) = T_C1C0.linear()(y, x);
  const Eigen::Vector3d t = T_C1C0.translation();
  c.T = io_detail::check_stereo_translation(r, "T_BS", cv::Vec3d(t.x(), t.y(), t.z()));
  c.source = l.path() + " + " + r.path();
  return c;
}

// Kalibr camchain.yaml: cam0 = left, cam1 = right, cam1.T_cn_cnm1 maps cam0 points to cam1.
StereoCalibration read_kalibr_pair(const FieldReader& r) {
  const FieldReader c0 = r.child("cam0"), c1 = r.child("cam1");
  StereoCalibration c;
  c.left = io_detail::read_euroc_intrinsics(c0);
  c.right = io_detail::read_euroc_intrinsics(c1);
  if (c.left.image_size != c.right.image_size)
    c1.fail("resolution", "differs from cam0's (" + std::to_string(c.left.image_size.width) + "x" +
                              std::to_string(c.left.image_size.height) + ")");
  if (c.left.model != c.right.model)
    c1.fail("distortion_model", "differs from cam0's (both cameras must share one model)");
  const Eigen::Isometry3d T = io_detail::read_rigid(c1, "T_cn_cnm1");
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) c.R(y, x) = T.linear()(y, x);
  const Eigen::Vector3d t = T.translation();
  c.T = io_detail::check_stereo_translation(c1, "T_cn_cnm1", cv::Vec3d(t.x(), t.y(), t.z()));
  c.source = r.path();
  return c;
}

[[noreturn]] void unrecognised(const FieldReader& r, const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, r.path() + ": not a recognised " + what);
}

}  // namespace

StereoCalibration read_stereo_calibration(const std::string& path, const std::string& right_path) {
  const FieldReader r(path);
  if (io_detail::is_euroc_sensor(r)) {
    if (right_path.empty())
      throw Error(ErrorCode::InvalidArgument,
                  path +
                      ": an EuRoC sensor.yaml describes one camera: give the right camera's "
                      "sensor.yaml as well");
    const FieldReader rr(right_path);
    if (!io_detail::is_euroc_sensor(rr))
      unrecognised(rr,
                   "EuRoC sensor.yaml (no camera_model, intrinsics or T_BS) for the right camera");
    return read_euroc_pair(r, rr);
  }
  if (io_detail::is_kalibr_camchain(r)) {
    if (!right_path.empty())
      throw Error(ErrorCode::InvalidArgument, right_path + ": a Kalibr camchain (" + path +
                                                  ") holds both cameras; no second file is used");
    return read_kalibr_pair(r);
  }
  if (!right_path.empty())
    throw Error(ErrorCode::InvalidArgument,
                right_path +
                    ": a second calibration file is only used with EuRoC sensor.yaml "
                    "pairs, and " +
                    path + " is not one");
  if (r.has("baseline")) return read_rectified(r);
  if (r.has("K1") || r.has("M1")) return read_opencv_stereo(r);
  unrecognised(r,
               "stereo calibration: expected K1 D1 K2 D2 R T (OpenCV), fx cx cy baseline "
               "(rectified), an EuRoC sensor.yaml pair (camera_model, intrinsics, T_BS) or a "
               "Kalibr camchain.yaml (cam0, cam1)");
}

CameraIntrinsics read_camera_intrinsics(const std::string& path) {
  const FieldReader r(path);
  if (io_detail::is_euroc_sensor(r)) return io_detail::read_euroc_intrinsics(r);
  if (io_detail::is_kalibr_camchain(r)) return io_detail::read_euroc_intrinsics(r.child("cam0"));
  const std::string k = r.first_present({"K1", "K", "M1", "camera_matrix"});
  CameraIntrinsics c;
  if (!k.empty()) {
    c.K = io_detail::read_camera_matrix(r, k);
    c.image_size = io_detail::read_image_size(r);
  } else if (r.has("fx")) {
    c = read_fx_cx_cy(r);
  } else {
    unrecognised(r,
                 "camera calibration: expected K1 [D1] (or K, camera_matrix), fx fy cx cy [D] or "
                 "an EuRoC sensor.yaml");
  }
  const std::string d = r.first_present({"D1", "D", "distortion_coefficients"});
  if (!d.empty()) c.D = io_detail::read_distortion(r, d);
  c.model = io_detail::read_lens_model(r);
  return c;
}

StereoCalibration with_image_size(StereoCalibration c, cv::Size frame,
                                  const std::string& frame_name) {
  auto sz = [](cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); };
  if (frame.width <= 0 || frame.height <= 0)
    throw Error(ErrorCode::InvalidArgument, frame_name + ": empty image, no size for " + c.source);
  for (CameraIntrinsics* cam : {&c.left, &c.right}) {
    if (cam->image_size.empty())
      cam->image_size = frame;
    else if (cam->image_size != frame)
      throw Error(ErrorCode::InvalidArgument, c.source + ": image size " + sz(cam->image_size) +
                                                  " but " + frame_name + " is " + sz(frame));
  }
  return c;
}

}  // namespace uav
