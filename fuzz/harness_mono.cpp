// Fuzz harness: MonoObstacleDetector (fallback backend) on two small frames whose size,
// pixels, camera motion and a few parameters come from the fuzz input.
#include <uav/error.hpp>
#include <uav/mono_detector.hpp>
#include <uav/runtime.hpp>

#include <cstdint>

#include "harnesses.hpp"

namespace {

// Byte `i` of the input, cycling (0 when there is none).
uint8_t byte(const uint8_t* data, size_t size, size_t i) {
  return size == 0 ? 0 : data[i % size];
}

// Frames blend smooth blobs (so features exist) with raw input bytes.
void fill(cv::Mat& img, const uint8_t* data, size_t size, size_t& pos) {
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const int blob = ((x / 6 + y / 6) % 2) * 160;
      img.at<uint8_t>(y, x) = static_cast<uint8_t>((blob + byte(data, size, pos++)) / 2);
    }
}

}  // namespace

namespace uav::fuzz {

void fuzz_mono(const uint8_t* data, size_t size) {
  if (size < 8) return;
  const int width = 16 + data[0] % 80;   // 16..95 px
  const int height = 16 + data[1] % 64;  // 16..79 px
  uav::MonoParams p;
  p.concurrent = (data[2] & 1) != 0;
  p.remove_ground = (data[2] & 2) != 0;
  p.min_outline_points = 1 + data[3] % 8;
  p.mops.levels = 1 + data[4] % 4;

  uav::PinholeCamera camera;
  const double f = 0.8 * width;
  camera.K = cv::Matx33d(f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1);

  Eigen::Isometry3d pose_prev = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pose_cur = Eigen::Isometry3d::Identity();
  // Motion: -0.5..0.5 m sideways and along the view, a small yaw; may be zero (no baseline).
  pose_cur.translation() =
      Eigen::Vector3d((int(data[5]) - 128) / 256.0, 0, (int(data[6]) - 128) / 256.0);
  pose_cur.rotate(Eigen::AngleAxisd((int(data[7]) - 128) / 1024.0, Eigen::Vector3d::UnitY()));

  cv::Mat prev(height, width, CV_8UC1), cur(height, width, CV_8UC1);
  size_t pos = 0;
  fill(prev, data + 8, size - 8, pos);
  fill(cur, data + 8, size - 8, pos);
  try {
    uav::MonoObstacleDetector det(fallback_runtime(), camera, p);
    det.detect(prev, cur, pose_prev, pose_cur);
  } catch (const uav::Error&) {
  }
}

}  // namespace uav::fuzz
