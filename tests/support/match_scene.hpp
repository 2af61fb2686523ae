// Seeded inputs for descriptor matching, shared by its tests and benchmarks: random
// descriptors shaped like SIFT or MOPS, and points seen from two known camera poses.
#pragma once
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

namespace uav::testkit {

/// n x dim CV_32FC1, rows uniform in [0, 1)^dim scaled to unit L2 norm (SIFT-like).
inline cv::Mat random_sift_descriptors(int n, int dim, unsigned seed) {
  cv::Mat m(n, dim, CV_32FC1);
  if (m.empty()) return m;
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const double s = cv::norm(m.row(i));
    if (s > 0) m.row(i) *= 1.0 / s;
  }
  return m;
}

/// n x dim CV_32FC1, rows Gaussian then bias/gain normalised to zero mean and unit variance
/// (MOPS-like); a row of one element stays 0.
inline cv::Mat random_mops_descriptors(int n, int dim, unsigned seed) {
  cv::Mat m(n, dim, CV_32FC1);
  if (m.empty()) return m;
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::NORMAL, 0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    cv::Scalar mean, sd;
    cv::meanStdDev(m.row(i), mean, sd);
    m.row(i) -= mean[0];
    if (sd[0] > 0) m.row(i) *= 1.0 / sd[0];
  }
  return m;
}

/// Two views of one pinhole camera (640x480, f = 500 px) with camera-to-world poses
/// X_w = R * X_c + t, and n world points seen inside both images: pa[i] / pb[i] are the pixels
/// of point i in view a / b.
struct TwoViewScene {
  cv::Matx33d K{500, 0, 320, 0, 500, 240, 0, 0, 1};
  cv::Matx33d R_a = cv::Matx33d::eye(), R_b;
  cv::Vec3d t_a{0, 0, 0}, t_b{0.6, -0.05, 0.2};
  std::vector<cv::Vec3d> world;
  std::vector<cv::Point2f> pa, pb;

  /// Pixel of world point X in the view with pose (R, t).
  cv::Point2f project(const cv::Matx33d& R, const cv::Vec3d& t, const cv::Vec3d& X) const {
    const cv::Vec3d c = K * (R.t() * (X - t));
    return cv::Point2f(float(c[0] / c[2]), float(c[1] / c[2]));
  }
};

inline TwoViewScene make_two_view_scene(int n, unsigned seed) {
  TwoViewScene s;
  const double yaw = 4.0 * CV_PI / 180.0, pitch = -1.5 * CV_PI / 180.0;
  const cv::Matx33d Ry(std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw));
  const cv::Matx33d Rx(1, 0, 0, 0, std::cos(pitch), -std::sin(pitch), 0, std::sin(pitch),
                       std::cos(pitch));
  s.R_b = Ry * Rx;
  cv::RNG rng(seed);
  auto inside = [](cv::Point2f p) { return p.x >= 0 && p.y >= 0 && p.x < 640 && p.y < 480; };
  while (int(s.world.size()) < n) {
    const double z = rng.uniform(3.0, 25.0);
    const cv::Vec3d X(rng.uniform(-0.7, 0.7) * z, rng.uniform(-0.5, 0.5) * z, z);
    const cv::Vec3d in_b = s.R_b.t() * (X - s.t_b);
    if (in_b[2] < 1.0) continue;
    const cv::Point2f a = s.project(s.R_a, s.t_a, X), b = s.project(s.R_b, s.t_b, X);
    if (!inside(a) || !inside(b)) continue;
    s.world.push_back(X);
    s.pa.push_back(a);
    s.pb.push_back(b);
  }
  return s;
}

}  // namespace uav::testkit
