// write_stereo_calibration / write_camera_intrinsics: OpenCV FileStorage YAML, written
// atomically, in the forms read_stereo_calibration / read_camera_intrinsics read.
#include <functional>
#include <opencv2/core.hpp>

#include "uav/calibration.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"

namespace uav {

namespace {

void write_size(cv::FileStorage& fs, cv::Size s) {
  if (s.width <= 0 || s.height <= 0) return;
  fs << "image_width" << s.width << "image_height" << s.height;
}

void write_yaml(const std::string& path, const std::function<void(cv::FileStorage&)>& body) {
  std::string text;
  try {
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    body(fs);
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    throw Error(ErrorCode::Io, path + ": cannot format calibration (" + e.err + ")");
  }
  write_file(path, text);
}

}  // namespace

void write_stereo_calibration(const std::string& path, const StereoCalibration& c) {
  write_yaml(path, [&](cv::FileStorage& fs) {
    if (c.rectified) {
      fs << "fx" << c.left.K(0, 0) << "fy" << c.left.K(1, 1) << "cx" << c.left.K(0, 2) << "cy"
         << c.left.K(1, 2) << "baseline" << cv::norm(c.T);
      write_size(fs, c.left.image_size);
      return;
    }
    fs << "K1" << cv::Mat(c.left.K) << "D1" << c.left.D << "K2" << cv::Mat(c.right.K) << "D2"
       << c.right.D << "R" << cv::Mat(c.R) << "T" << cv::Mat(c.T);
    if (c.left.model == LensModel::Equidistant)
      fs << "distortion_model"
         << "equidistant";
    write_size(fs, c.left.image_size);
  });
}

void write_camera_intrinsics(const std::string& path, const CameraIntrinsics& c) {
  write_yaml(path, [&](cv::FileStorage& fs) {
    fs << "fx" << c.K(0, 0) << "fy" << c.K(1, 1) << "cx" << c.K(0, 2) << "cy" << c.K(1, 2);
    if (!c.D.empty()) fs << "D" << c.D;
    if (c.model == LensModel::Equidistant)
      fs << "distortion_model"
         << "equidistant";
    write_size(fs, c.image_size);
  });
}

}  // namespace uav
