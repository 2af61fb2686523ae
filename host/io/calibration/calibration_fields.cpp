// Validated calibration fields: each check throws naming the file and the field.
#include "calibration/calibration_fields.hpp"

#include <cmath>
#include <sstream>

namespace uav::io_detail {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Max |R^T R - I| of a 3x3 block and its determinant.
void rotation_error(const cv::Matx33d& R, double& err, double& det) {
  const cv::Matx33d E = R.t() * R - cv::Matx33d::eye();
  err = 0;
  for (int i = 0; i < 9; ++i) err = std::max(err, std::fabs(E.val[i]));
  det = cv::determinant(R);
}

}  // namespace

cv::Matx33d read_camera_matrix(const FieldReader& r, const std::string& field) {
  const cv::Mat m = r.matrix(field, 3, 3);
  cv::Matx33d K(m.ptr<double>());
  if (!(K(0, 0) > 0)) r.fail(field, "focal length fx must be > 0, got " + num(K(0, 0)));
  if (!(K(1, 1) > 0)) r.fail(field, "focal length fy must be > 0, got " + num(K(1, 1)));
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || std::fabs(K(2, 2) - 1) > 1e-12)
    r.fail(field, "not a camera matrix (expected [fx s cx; 0 fy cy; 0 0 1])");
  return K;
}

cv::Mat read_distortion(const FieldReader& r, const std::string& field) {
  if (!r.has(field)) return cv::Mat();
  cv::Mat d = r.matrix(field, 1, -1);
  if (d.empty()) return cv::Mat();
  const int n = d.cols;
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    r.fail(field, "expected 4, 5, 8, 12 or 14 distortion coefficients, got " + std::to_string(n));
  return d.clone();
}

cv::Size read_image_size(const FieldReader& r) {
  const auto w = r.optional_integer("image_width");
  const auto h = r.optional_integer("image_height");
  if (w.has_value() != h.has_value())
    r.fail(w ? "image_height" : "image_width", "missing (give both image_width and image_height)");
  if (!w) return {};
  if (*w < 1 || *w > 65535) r.fail("image_width", "must be 1..65535, got " + std::to_string(*w));
  if (*h < 1 || *h > 65535) r.fail("image_height", "must be 1..65535, got " + std::to_string(*h));
  return {*w, *h};
}

cv::Matx33d read_rotation(const FieldReader& r, const std::string& field) {
  const cv::Mat m = r.matrix(field, 3, 3);
  cv::Matx33d R(m.ptr<double>());
  double err = 0, det = 0;
  rotation_error(R, err, det);
  if (err > 1e-4 || det < 0)
    r.fail(field, "not a rotation matrix (|R^T R - I| = " + num(err) + ", det = " + num(det) + ")");
  return R;
}

double check_baseline(const FieldReader& r, const std::string& field, double b) {
  if (!(b > 0)) r.fail(field, "baseline must be > 0 metres, got " + num(b));
  if (b > 5)
    r.fail(field, "baseline " + num(b) + " is over 5 m: translations must be in metres (mm?)");
  return b;
}

cv::Vec3d read_stereo_translation(const FieldReader& r, const std::string& field) {
  const cv::Mat m = r.matrix(field, 1, -1);
  if (m.cols != 3) r.fail(field, "expected a 3x1 vector, got " + shape_of(m.t()));
  return check_stereo_translation(r, field,
                                  cv::Vec3d(m.at<double>(0), m.at<double>(1), m.at<double>(2)));
}

cv::Vec3d check_stereo_translation(const FieldReader& r, const std::string& field,
                                   const cv::Vec3d& T) {
  check_baseline(r, field, cv::norm(T));
  if (!(T[0] < 0) || std::fabs(T[0]) < std::max(std::fabs(T[1]), std::fabs(T[2])))
    r.fail(field, "expected the right camera to the right of the left one (T ~ (-B, 0, 0)), got (" +
                      num(T[0]) + ", " + num(T[1]) + ", " + num(T[2]) +
                      "): left and right swapped?");
  return T;
}

LensModel read_lens_model(const FieldReader& r) {
  if (!r.has("distortion_model")) return LensModel::RadTan;
  const std::string m = r.text("distortion_model");
  if (m == "equidistant" || m == "fisheye") return LensModel::Equidistant;
  if (m != "radtan" && m != "radial-tangential")
    r.fail("distortion_model", "'" + m + "' is not supported (radtan or equidistant)");
  return LensModel::RadTan;
}

bool is_kalibr_camchain(const FieldReader& r) {
  return r.has("cam0") && r.has("cam1");
}

bool is_euroc_sensor(const FieldReader& r) {
  return r.has("camera_model") || r.has("intrinsics") || r.has("T_BS");
}

Eigen::Isometry3d read_T_BS(const FieldReader& r) {
  return read_rigid(r, "T_BS");
}

Eigen::Isometry3d read_rigid(const FieldReader& r, const std::string& field) {
  const cv::Mat m = r.matrix(field, 4, 4);
  Eigen::Matrix4d T;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) T(y, x) = m.at<double>(y, x);
  if (T(3, 0) != 0 || T(3, 1) != 0 || T(3, 2) != 0 || T(3, 3) != 1)
    r.fail(field, "last row must be 0 0 0 1");
  cv::Matx33d R;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) R(y, x) = T(y, x);
  double err = 0, det = 0;
  rotation_error(R, err, det);
  if (err > 1e-4 || det < 0)
    r.fail(field, "not a rigid transform (|R^T R - I| = " + num(err) + ", det = " + num(det) + ")");
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.matrix() = T;
  return iso;
}

CameraIntrinsics read_euroc_intrinsics(const FieldReader& r) {
  if (r.has("sensor_type")) {
    const std::string type = r.text("sensor_type");
    if (type != "camera") r.fail("sensor_type", "'" + type + "' is not a camera");
  }
  const std::string model = r.text("camera_model");
  if (model != "pinhole") r.fail("camera_model", "'" + model + "' is not supported (only pinhole)");
  const cv::Mat in = r.matrix("intrinsics", 1, 4);
  CameraIntrinsics c;
  const double fu = in.at<double>(0), fv = in.at<double>(1);
  if (!(fu > 0) || !(fv > 0))
    r.fail("intrinsics", "focal lengths fu, fv must be > 0, got " + num(fu) + ", " + num(fv));
  c.K = cv::Matx33d(fu, 0, in.at<double>(2), 0, fv, in.at<double>(3), 0, 0, 1);
  // EuRoC sensor.yaml: distortion_coefficients; Kalibr camchain: distortion_coeffs.
  const std::string dist = r.text("distortion_model");
  const std::string coeffs = r.first_present({"distortion_coefficients", "distortion_coeffs"});
  if (dist == "radtan" || dist == "radial-tangential" || dist == "equidistant" || dist == "equi" ||
      dist == "fisheye") {
    if (coeffs.empty()) r.fail("distortion_coeffs", "missing (distortion_model is " + dist + ")");
    c.D = r.matrix(coeffs, 1, 4).clone();
    c.model = dist.rfind("radtan", 0) == 0 || dist == "radial-tangential" ? LensModel::RadTan
                                                                          : LensModel::Equidistant;
  } else if (dist != "none") {
    r.fail("distortion_model",
           "'" + dist + "' is not supported (radtan / radial-tangential, equidistant or none)");
  }
  const cv::Mat res = r.matrix("resolution", 1, 2);
  const double w = res.at<double>(0), h = res.at<double>(1);
  if (w < 1 || h < 1 || w != std::floor(w) || h != std::floor(h) || w > 65535 || h > 65535)
    r.fail("resolution", "expected [width height] in pixels, got [" + num(w) + " " + num(h) + "]");
  c.image_size = cv::Size(int(w), int(h));
  return c;
}

}  // namespace uav::io_detail
