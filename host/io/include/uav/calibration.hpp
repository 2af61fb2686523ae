// Camera calibration: reading mono and stereo calibration files (OpenCV FileStorage, EuRoC/ASL
// sensor.yaml, pre-rectified fx cx cy baseline), and Bouguet rectification maps.
#pragma once
#include <opencv2/core.hpp>
#include <string>

namespace uav {

/// Lens distortion model of a pinhole camera.
enum class LensModel {
  RadTan,       ///< OpenCV's radial-tangential: D = k1 k2 p1 p2 [k3 ...]
  Equidistant,  ///< fisheye (cv::fisheye, Kalibr "equidistant"): D = k1 k2 k3 k4 of theta
};

/// Pinhole camera with a distortion model. Pixel centres are at integer coordinates.
struct CameraIntrinsics {
  cv::Matx33d K = cv::Matx33d::eye();  ///< [fx 0 cx; 0 fy cy; 0 0 1], pixels
  /// 1xN CV_64F; RadTan: (k1 k2 p1 p2 [k3 ...]), N in {4,5,8,12,14}; Equidistant: N = 4;
  /// empty = none.
  cv::Mat D;
  LensModel model = LensModel::RadTan;
  cv::Size image_size;  ///< 0x0 when the file does not say
};

/// A calibrated stereo rig. Frames: camera x right, y down, z forward. Extrinsics map a point
/// from the left camera to the right one: x_r = R x_l + T, metres (so T ~ (-baseline, 0, 0)).
struct StereoCalibration {
  CameraIntrinsics left, right;
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T;
  /// True for the pre-rectified "fx cx cy baseline" form: images need no remapping,
  /// D is empty, R = I, T = (-baseline, 0, 0), left.K == right.K.
  bool rectified = false;
  std::string source;  ///< the file(s) it was read from
};

/// Reads a stereo calibration. Accepted forms (detected from the fields):
///  (a) OpenCV FileStorage YAML/XML/JSON with K1 D1 K2 D2 R T [image_width image_height], as
///      cv::stereoCalibrate output is usually saved (M1/M2 accepted for K1/K2). T in metres.
///  (b) an EuRoC/ASL sensor.yaml pair: `path` = left camera, `right_path` = right camera;
///      camera_model pinhole, intrinsics [fu fv cu cv], distortion_model radtan
///      (radial-tangential), distortion_coefficients [k1 k2 p1 p2], resolution [w h], T_BS
///      (sensor-to-body, 4x4 row-major). The extrinsics are T_C1C0 = inv(T_BS1) * T_BS0.
///  (c) a pre-rectified rig: fx cx cy baseline (metres) [fy] [image_width image_height].
///  (d) a Kalibr camchain.yaml: cam0 (left) and cam1 (right), each with camera_model pinhole,
///      intrinsics [fu fv pu pv], distortion_model radtan or equidistant, distortion_coeffs
///      [4], resolution [w h]; cam1.T_cn_cnm1 (4x4, cam0 -> cam1) is the extrinsics.
/// Sensor.yaml files (b) may use the equidistant model too. Equidistant rigs are rectified
/// with cv::fisheye (make_rectification).
/// Throws Error{Io} for a missing/unreadable/unparsable file and Error{InvalidArgument}
/// "<file>: field <F>: ..." for a missing field, wrong matrix size, non-finite value,
/// non-positive focal length, |T| == 0 or |T| > 5 m (millimetres?), a right camera that is not
/// to the right (T.x >= 0), a non-rotation R, or an unsupported EuRoC model name.
StereoCalibration read_stereo_calibration(const std::string& path,
                                          const std::string& right_path = "");

/// `c` with the size of its frames: where the file gave no image size (the pre-rectified
/// "fx cx cy baseline" form usually has none) both cameras get `frame`; where it gave one, it
/// must be `frame`. Throws Error{InvalidArgument} "<c.source>: image size WxH but
/// <frame_name> is W'xH'" on a mismatch or an empty `frame`.
StereoCalibration with_image_size(StereoCalibration c, cv::Size frame,
                                  const std::string& frame_name);

/// Reads one camera: K1/D1 (or K/D, M1, camera_matrix/distortion_coefficients) with optional
/// image_width/image_height, or fx fy cx cy [D] [image_width image_height], an EuRoC
/// sensor.yaml, or cam0 of a Kalibr camchain.yaml. Errors as read_stereo_calibration.
CameraIntrinsics read_camera_intrinsics(const std::string& path);

/// Writes `c` atomically as OpenCV FileStorage YAML: the fx fy cx cy baseline form when
/// c.rectified, else K1 D1 K2 D2 R T (both with image_width image_height when known).
/// read_stereo_calibration reads it back. Throws Error{Io}.
void write_stereo_calibration(const std::string& path, const StereoCalibration& c);

/// Writes one camera as YAML: fx fy cx cy [D] [image_width image_height]. Throws Error{Io}.
void write_camera_intrinsics(const std::string& path, const CameraIntrinsics& c);

/// A rectified stereo geometry: both rectified cameras share K = [fx 0 cx; 0 fy cy; 0 0 1]
/// and the right one sits at (+baseline, 0, 0) in the rectified left frame, so a left pixel
/// (x, y) with disparity d matches right pixel (x - d, y) and has depth Z = fx * baseline / d.
struct RectifiedStereo {
  cv::Size size;                          ///< rectified image size (= the input size)
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pixels
  double baseline = 0;                    ///< metres, > 0
  /// Reprojection: [X Y Z W]^T = Q [x y d 1]^T, point = (X, Y, Z) / W in the rectified left
  /// camera frame (metres), as cv::reprojectImageTo3D uses it.
  cv::Matx44d Q;
  /// cv::remap maps (CV_32FC1, size `size`): rectified pixel -> source pixel. Empty when the
  /// calibration was already rectified (no remapping needed).
  cv::Mat map_left_x, map_left_y, map_right_x, map_right_y;
  cv::Matx33d R1 = cv::Matx33d::eye();  ///< rotation original left -> rectified left camera
  cv::Matx34d P1;                       ///< projection of the rectified left camera
  bool identity() const { return map_left_x.empty(); }
};

/// Bouguet rectification (cv::stereoRectify with CALIB_ZERO_DISPARITY, alpha 0, same output
/// size) and cv::initUndistortRectifyMap (CV_32FC1); for equidistant cameras the cv::fisheye
/// versions (balance 0: only valid pixels, the same output size). Both cameras must share one
/// model. For c.rectified: no maps, identity R1,
/// Q from fx cx cy baseline. Throws Error{InvalidArgument} naming c.source when the image size
/// is unknown (set c.left.image_size / c.right.image_size from the images first).
RectifiedStereo make_rectification(const StereoCalibration& c);

/// Maps a pixel of the rectified left image back to the original (distorted) left image:
/// the rectified ray is rotated by R1^T and projected through K1/D1 (cv::projectPoints).
/// Identity for a pre-rectified calibration.
cv::Point2f rectified_to_original_left(const RectifiedStereo& r, const StereoCalibration& c,
                                       cv::Point2f p);

/// The inverse: an original left pixel to the rectified left image (cv::undistortPoints with
/// R1, P1). Identity for a pre-rectified calibration.
cv::Point2f original_to_rectified_left(const RectifiedStereo& r, const StereoCalibration& c,
                                       cv::Point2f p);

}  // namespace uav
