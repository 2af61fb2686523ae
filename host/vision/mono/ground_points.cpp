// RANSAC ground plane over the triangulated points (see ground_points.hpp).
#include "ground_points.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace uav::mono {

namespace {

cv::Vec3d vec(const MonoPoint* m) {
  return {m->point.x, m->point.y, m->point.z};
}

constexpr int kIterations = 300;
constexpr int kRefits = 2;

// The least-squares plane (n, d) of the flagged points, n towards `up`; false when it is
// tilted beyond cos_tilt or does not lie below the camera.
bool refit(const std::vector<const MonoPoint*>& pts, const std::vector<bool>& flagged,
           const cv::Vec3d& up, double cos_tilt, cv::Vec4d& plane) {
  cv::Vec3d mean(0, 0, 0);
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (flagged[i]) {
      mean += vec(pts[i]);
      ++n;
    }
  mean /= double(n);
  cv::Matx33d cov = cv::Matx33d::zeros();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (flagged[i]) {
      const cv::Vec3d d = vec(pts[i]) - mean;
      cov += d * d.t();
    }
  cv::Vec3d values;
  cv::Matx33d vectors;
  cv::eigen(cov, values, vectors);  // descending: the normal is the last row
  cv::Vec3d normal(vectors(2, 0), vectors(2, 1), vectors(2, 2));
  if (normal.dot(up) < 0) normal = -normal;
  const double d = -normal.dot(mean);
  if (normal.dot(up) < cos_tilt || d <= 0) return false;
  plane = cv::Vec4d(normal[0], normal[1], normal[2], d);
  return true;
}

}  // namespace

std::vector<bool> ground_points(const std::vector<const MonoPoint*>& pts, const MonoParams& p,
                                cv::Vec4d* plane) {
  std::vector<bool> best(pts.size(), false);
  if (plane) *plane = cv::Vec4d(0, 0, 0, 0);
  if (!p.remove_ground || int(pts.size()) < std::max(3, p.ground_min_points)) return best;
  const cv::Vec3d up = cv::normalize(p.up_camera);
  const double cos_tilt = std::cos(p.ground_max_tilt_deg * M_PI / 180.0);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  int best_count = 0;
  std::vector<bool> in(pts.size());
  for (int it = 0; it < kIterations; ++it) {
    const cv::Vec3d a = vec(pts[pick(rng)]), b = vec(pts[pick(rng)]), c = vec(pts[pick(rng)]);
    cv::Vec3d n = (b - a).cross(c - a);
    const double len = cv::norm(n);
    if (len < 1e-9) continue;
    n /= len;
    if (n.dot(up) < 0) n = -n;
    if (n.dot(up) < cos_tilt) continue;
    const double d = -n.dot(a);  // plane n.X + d = 0; the camera centre is at height d
    if (d <= 0) continue;        // the plane must lie below the camera
    int count = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const cv::Vec3d x = vec(pts[i]);
      in[i] = std::abs(n.dot(x) + d) <= p.ground_tolerance_m + p.ground_tolerance_ratio * x[2];
      count += in[i];
    }
    if (count > best_count) {
      best_count = count;
      best = in;
      if (plane) *plane = cv::Vec4d(n[0], n[1], n[2], d);
    }
  }
  // The sampled plane passes through three noisy points: refit it to its inliers (least
  // squares) while that keeps the tilt limit and does not lose inliers.
  for (int round = 0; round < kRefits && best_count >= 3; ++round) {
    cv::Vec4d fit;
    if (!refit(pts, best, up, cos_tilt, fit)) break;
    int count = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const cv::Vec3d x = vec(pts[i]);
      in[i] = std::abs(fit[0] * x[0] + fit[1] * x[1] + fit[2] * x[2] + fit[3]) <=
              p.ground_tolerance_m + p.ground_tolerance_ratio * x[2];
      count += in[i];
    }
    if (count < best_count) break;
    best_count = count;
    best = in;
    if (plane) *plane = fit;
  }
  if (best_count < p.ground_min_points) {
    std::fill(best.begin(), best.end(), false);
    if (plane) *plane = cv::Vec4d(0, 0, 0, 0);
  }
  return best;
}

}  // namespace uav::mono
