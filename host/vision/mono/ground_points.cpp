// RANSAC ground plane over the triangulated points (see ground_points.hpp).
#include "ground_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "fallback/simd_clones.hpp"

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

// The number of points (coordinate arrays x, y, z) near the ground plane g: near_ground's test,
// the same operations per point in one loop (vectorised in its SIMD clones).
UAV_SIMD_CLONES int count_near_ground(const double* x, const double* y, const double* z, int n,
                                      double g0, double g1, double g2, double g3, double tol_m,
                                      double tol_ratio) {
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const double zi = z[i];
    const double nr = (g0 * x[i] + g1 * y[i]) / zi + g2;
    const double residual = zi + g3 / nr;
    count += (zi > 0) & (nr < 0) & (std::abs(residual) <= tol_m + tol_ratio * zi);
  }
  return count;
}

}  // namespace

double ground_depth_residual(const cv::Point3d& x, const cv::Vec4d& g) {
  if (!(x.z > 0)) return -std::numeric_limits<double>::infinity();
  const double nr = (g[0] * x.x + g[1] * x.y) / x.z + g[2];  // n . ray, ray = x / z
  if (nr >= 0) return -std::numeric_limits<double>::infinity();
  return x.z + g[3] / nr;
}

bool near_ground(const cv::Point3d& x, const cv::Vec4d& g, const MonoParams& p) {
  return std::abs(ground_depth_residual(x, g)) <=
         p.ground_tolerance_m + p.ground_tolerance_ratio * x.z;
}

std::vector<bool> ground_points(const std::vector<const MonoPoint*>& pts, const MonoParams& p,
                                cv::Vec4d* plane) {
  std::vector<bool> best(pts.size(), false);
  if (plane) *plane = cv::Vec4d(0, 0, 0, 0);
  if (!p.remove_ground || int(pts.size()) < std::max(3, p.ground_min_points)) return best;
  const cv::Vec3d up = cv::normalize(p.up_camera);
  const double cos_tilt = std::cos(p.ground_max_tilt_deg * M_PI / 180.0);
  // Hypotheses from points below the camera centre only (the ground lies below it): where the
  // ground holds a fifth of the points, a triple drawn from all of them is all ground once in
  // 125 draws, and 300 draws may miss the plane.
  std::vector<cv::Vec3d> below;
  for (const MonoPoint* m : pts)
    if (vec(m).dot(up) < 0) below.push_back(vec(m));
  if (below.size() < 3) return best;
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, below.size() - 1);
  int best_count = 0;
  cv::Vec4d best_plane(0, 0, 0, 0);
  std::vector<bool> in(pts.size());
  std::vector<double> px, py, pz;
  for (const MonoPoint* m : pts) {
    px.push_back(m->point.x);
    py.push_back(m->point.y);
    pz.push_back(m->point.z);
  }
  // A hypothesis's inliers are counted first; they are flagged only for a new best.
  auto count_inliers = [&](const cv::Vec4d& g) {
    return count_near_ground(px.data(), py.data(), pz.data(), int(pts.size()), g[0], g[1], g[2],
                             g[3], p.ground_tolerance_m, p.ground_tolerance_ratio);
  };
  auto inliers = [&](const cv::Vec4d& g) {
    int count = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      in[i] = near_ground(pts[i]->point, g, p);
      count += in[i];
    }
    return count;
  };
  for (int it = 0; it < kIterations; ++it) {
    const cv::Vec3d a = below[pick(rng)], b = below[pick(rng)], c = below[pick(rng)];
    cv::Vec3d n = (b - a).cross(c - a);
    const double len = cv::norm(n);
    if (len < 1e-9) continue;
    n /= len;
    if (n.dot(up) < 0) n = -n;
    if (n.dot(up) < cos_tilt) continue;
    const double d = -n.dot(a);  // plane n.X + d = 0; the camera centre is at height d
    if (d <= 0) continue;        // the plane must lie below the camera
    cv::Vec4d g(n[0], n[1], n[2], d);
    if (count_inliers(g) <= best_count) continue;
    int count = inliers(g);
    // A plane through three noisy points is tilted a little, and along the rays of far ground
    // points a little tilt is a large depth difference: refit each new best to its inliers
    // (least squares) while that keeps the tilt limit and does not lose inliers.
    std::vector<bool> kept = in;
    for (int round = 0; round < kRefits && count >= 3; ++round) {
      cv::Vec4d fit;
      if (!refit(pts, kept, up, cos_tilt, fit)) break;
      const int refit_count = inliers(fit);
      if (refit_count < count) break;
      count = refit_count;
      kept = in;
      g = fit;
    }
    if (count > best_count) {
      best_count = count;
      best = kept;
      best_plane = g;
    }
  }
  if (plane) *plane = best_plane;
  if (best_count < p.ground_min_points) {
    std::fill(best.begin(), best.end(), false);
    if (plane) *plane = cv::Vec4d(0, 0, 0, 0);
  }
  return best;
}

}  // namespace uav::mono
