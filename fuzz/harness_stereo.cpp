// Fuzz harness: StereoObstacleDetector (fallback backend) on a small rectified rig, with
// the image size, a few parameters and both images' pixels taken from the fuzz input.
#include <uav/error.hpp>
#include <uav/runtime.hpp>
#include <uav/stereo_detector.hpp>

#include <cstdint>

#include "harnesses.hpp"

namespace {

// Fills an image with the bytes from `pos` on, cycling (zeros when there are none).
void fill(cv::Mat& img, const uint8_t* data, size_t size, size_t& pos) {
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<uint8_t>(y, x) = size == 0 ? 0 : data[pos++ % size];
}

}  // namespace

namespace uav::fuzz {

void fuzz_stereo(const uint8_t* data, size_t size) {
  if (size < 4) return;
  const int width = 24 + data[0] % 72;   // 24..95 px
  const int height = 16 + data[1] % 48;  // 16..63 px
  uav::StereoParams p;
  p.matcher.sad.num_disparities = 1 + data[2] % 24;
  p.matcher.sad.block_size = 3 + 2 * (data[3] % 4);  // 3, 5, 7, 9
  p.vehicle.diameter_m = 0.1;
  p.vehicle.margin_m = 0.05;

  uav::StereoCalibration calib;
  calib.rectified = true;
  const double f = 0.8 * width;
  calib.left.K = cv::Matx33d(f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1);
  calib.left.image_size = cv::Size(width, height);
  calib.right = calib.left;
  calib.T = cv::Vec3d(-0.12, 0, 0);

  cv::Mat left(height, width, CV_8UC1), right(height, width, CV_8UC1);
  size_t pos = 0;
  fill(left, data + 4, size - 4, pos);
  fill(right, data + 4, size - 4, pos);
  try {
    uav::StereoObstacleDetector det(fallback_runtime(), calib, p);
    det.detect(left, right);
  } catch (const uav::Error&) {
  }
}

}  // namespace uav::fuzz
