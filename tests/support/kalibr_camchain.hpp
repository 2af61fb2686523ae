// Writes a Kalibr camchain.yaml (cam0, cam1 with T_cn_cnm1) as Kalibr does, without an OpenCV
// header line: the fixture of the Kalibr reading and equidistant rectification tests.
#pragma once
#include <array>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "uav/calibration.hpp"

namespace uav::testkit {

/// `model`: Kalibr's distortion_model ("radtan", "equidistant"); each camera's first four
/// D coefficients are written. T_cn_cnm1 maps cam0 coordinates into cam1's (X1 = T X0);
/// `with_T` false leaves it out (a bad file).
inline void write_camchain(const std::string& path, const std::array<CameraIntrinsics, 2>& cams,
                           const std::string& model, const cv::Matx44d& T_cn_cnm1,
                           bool with_T = true) {
  std::ofstream f(path);
  f.precision(17);
  for (int i = 0; i < 2; ++i) {
    const CameraIntrinsics& c = cams[std::size_t(i)];
    f << "cam" << i << ":\n";
    if (i == 1 && with_T) {
      f << "  T_cn_cnm1:\n";
      for (int y = 0; y < 4; ++y)
        f << "  - [" << T_cn_cnm1(y, 0) << ", " << T_cn_cnm1(y, 1) << ", " << T_cn_cnm1(y, 2)
          << ", " << T_cn_cnm1(y, 3) << "]\n";
    }
    f << "  camera_model: pinhole\n  distortion_coeffs: [";
    for (int k = 0; k < 4; ++k) f << (k ? ", " : "") << c.D.at<double>(k);
    f << "]\n  distortion_model: " << model << "\n  intrinsics: [" << c.K(0, 0) << ", " << c.K(1, 1)
      << ", " << c.K(0, 2) << ", " << c.K(1, 2) << "]\n  resolution: [" << c.image_size.width
      << ", " << c.image_size.height << "]\n  rostopic: /cam" << i << "/image_raw\n";
  }
}

}  // namespace uav::testkit
