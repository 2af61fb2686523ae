// RANSAC ground-plane fit and the ground mask.
#include "stereo/ground_plane.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fallback/simd_clones.hpp"
#include "util/parallel.hpp"

namespace uav::stereo {

namespace {

constexpr float kFitRange = 8.0f;  // metres

struct Plane {
  cv::Vec3d n;
  double d;
};

/// The plane through three points, its normal on the side of `up`.
std::optional<Plane> plane_through(const cv::Vec3d& a, const cv::Vec3d& b, const cv::Vec3d& c,
                                   const cv::Vec3d& up) {
  cv::Vec3d n = (b - a).cross(c - a);
  const double len = cv::norm(n);
  if (len < 1e-9) return std::nullopt;
  n /= len;
  if (n.dot(up) < 0) n = -n;
  return Plane{n, -n.dot(a)};
}

/// One row of the ground mask: 255 where the depth is valid and its point's height above the
/// plane (n . p + d, p = z (nx_u / n0, yv, 1)) is within the tolerance. Every pixel is written,
/// without a branch (in vectors); n1_yv * z is normal[1] * yv * z as the scalar form rounds it.
UAV_SIMD_CLONES void ground_row(const float* depth, const double* nx, double n1_yv, double n2,
                                double d, double tolerance_m, int n, uchar* out) {
  for (int u = 0; u < n; ++u) {
    const double z = depth[u];
    const double h = nx[u] * z + n1_yv * z + n2 * z + d;
    out[u] = uchar(255 * ((z > 0) & (h <= ground_tolerance_at(tolerance_m, z))));
  }
}

/// One row of reclaim_vertical_faces over columns u0..u1, without a branch (in vectors): an
/// invalid depth keeps the column's face and mask; a valid non-ground pixel starts a face; a
/// ground pixel within rel_tol of the face is given back, any other one ends the face.
UAV_SIMD_CLONES void reclaim_row(const float* z, float* face, double rel_tol, int u0, int u1,
                                 uchar* m) {
  for (int u = u0; u < u1; ++u) {
    const float f = face[u], zu = z[u];
    const bool valid = zu > 0, ground = m[u] != 0;
    const bool same = (f > 0) & (std::abs(zu - f) <= rel_tol * f);
    face[u] = valid ? (ground ? (same ? f : 0.0f) : zu) : f;
    m[u] = uchar(m[u] & -int(!(valid & ground & same)));
  }
}

/// Within the search's tilt of its up direction, and below the camera.
bool plausible_ground(const Plane& p, const cv::Vec3d& up, double cos_max_tilt) {
  return p.n.dot(up) >= cos_max_tilt && p.d > 0.05;
}

}  // namespace

std::optional<GroundPlane> fit_ground_plane(const cv::Mat& depth, const Pinhole& cam,
                                            double tolerance_m, int step,
                                            const GroundSearch& search) {
  const cv::Vec3d up = cv::normalize(search.up);
  const double cos_max_tilt = std::cos(search.max_tilt_deg * CV_PI / 180);
  std::vector<cv::Vec3d> pts;
  for (int v = 0; v < depth.rows; v += step) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; u += step)
      // The ground that matters is near; far points (noisy, and walls) would tilt the fit.
      if (row[u] > 0 && row[u] < kFitRange) pts.push_back(cam.ray(u, v) * double(row[u]));
  }
  if (pts.size() < 50) return std::nullopt;
  cv::RNG rng(0x5eed);
  const int iterations = 200;
  std::optional<Plane> best;
  int best_count = 0;
  double best_score = 0;
  // Inliers, and points clearly below the plane (farther than 3 tolerances): the ground has
  // next to nothing under it, a level face above it (a box's top) has the ground itself. The
  // score weighs each point by the ground area its pixel covers (z^2), so that a band across
  // a near vertical face, many pixels of little area, does not outweigh the ground.
  auto inliers_of = [&](const Plane& p, std::vector<int>* idx, double* score = nullptr) {
    int count = 0;
    double sc = 0;
    for (int i = 0; i < int(pts.size()); ++i) {
      const double h = p.n.dot(pts[i]) + p.d;
      const double z = pts[i][2], tol = ground_tolerance_at(tolerance_m, z);
      if (std::abs(h) <= tol) {
        ++count;
        sc += z * z;
        if (idx) idx->push_back(i);
      } else if (h < -3 * tol) {
        sc -= 2 * z * z;
      }
    }
    if (score) *score = sc;
    return count;
  };
  // The same count and score for the hypotheses, without branches (a point's side of the
  // plane is a coin toss for the predictor): per point its coordinates, tolerance and weights
  // once, and a sum that adds 0 where the loop above adds nothing.
  const std::size_t np = pts.size();
  std::vector<double> px(np), py(np), pz(np), ptol(np), pin(np), pbelow(np);
  for (std::size_t i = 0; i < np; ++i) {
    px[i] = pts[i][0];
    py[i] = pts[i][1];
    pz[i] = pts[i][2];
    ptol[i] = ground_tolerance_at(tolerance_m, pz[i]);
    pin[i] = pz[i] * pz[i];
    pbelow[i] = -(2 * pz[i] * pz[i]);
  }
  // The most the points from i on can still add (all inliers): a hypothesis that cannot reach
  // the best score stops early. The margin is far above the sums' rounding (relative 1e-13),
  // so that no hypothesis that would have won is stopped.
  std::vector<double> can_add(np + 1, 0.0);
  for (std::size_t i = np; i-- > 0;) can_add[i] = can_add[i + 1] + pin[i];
  constexpr std::size_t kBlock = 64;
  auto score_of = [&](const Plane& p, double beat, double& score) {
    int count = 0;
    double sc = 0;
    const double n0 = p.n[0], n1 = p.n[1], n2 = p.n[2], d = p.d;
    const double margin = 1e-9 * (std::abs(beat) + can_add[0]);
    for (std::size_t i0 = 0; i0 < np; i0 += kBlock) {
      if (sc + can_add[i0] < beat - margin) {
        score = -std::numeric_limits<double>::infinity();  // cannot win
        return count;
      }
      for (std::size_t i = i0; i < std::min(np, i0 + kBlock); ++i) {
        const double h = n0 * px[i] + n1 * py[i] + n2 * pz[i] + d;
        const bool in = std::abs(h) <= ptol[i];
        const bool below = h < -3 * ptol[i];
        count += in;
        sc += in ? pin[i] : (below ? pbelow[i] : 0.0);
      }
    }
    score = sc;
    return count;
  };
  for (int it = 0; it < iterations; ++it) {
    const int n = int(pts.size());
    auto p =
        plane_through(pts[rng.uniform(0, n)], pts[rng.uniform(0, n)], pts[rng.uniform(0, n)], up);
    if (!p || !plausible_ground(*p, up, cos_max_tilt)) continue;
    double score = 0;
    const int c = score_of(*p, best_score, score);
    if (score > best_score) {
      best_score = score;
      best_count = c;
      best = p;
    }
  }
  if (!best || best_count < 50 || best_count < 0.05 * pts.size()) return std::nullopt;
  // Least-squares refit to the inliers (smallest eigenvector of their covariance).
  std::vector<int> idx;
  inliers_of(*best, &idx);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : idx) mean += Eigen::Vector3d(pts[i][0], pts[i][1], pts[i][2]);
  mean /= double(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : idx) {
    Eigen::Vector3d q = Eigen::Vector3d(pts[i][0], pts[i][1], pts[i][2]) - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d n = es.eigenvectors().col(0).normalized();
  if (n.dot(Eigen::Vector3d(up[0], up[1], up[2])) < 0) n = -n;
  Plane refined{cv::Vec3d(n.x(), n.y(), n.z()), -n.dot(mean)};
  if (!plausible_ground(refined, up, cos_max_tilt)) refined = *best;
  GroundPlane g;
  g.normal = refined.n;
  g.d = refined.d;
  g.inliers = inliers_of(refined, nullptr);
  return g;
}

cv::Mat ground_mask(const cv::Mat& depth, const Pinhole& cam, const GroundPlane& g,
                    double tolerance_m) {
  cv::Mat mask(depth.size(), CV_8UC1);
  std::vector<double> nx(std::size_t(depth.cols));  // normal[0] (u - cx) / fx per column
  for (int u = 0; u < depth.cols; ++u) nx[std::size_t(u)] = g.normal[0] * (u - cam.cx) / cam.fx;
  util::parallel_bands(depth.rows, 2, [&](int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      const float* row = depth.ptr<float>(v);
      uchar* out = mask.ptr<uchar>(v);
      const double yv = (v - cam.cy) / cam.fy;
      ground_row(row, nx.data(), g.normal[1] * yv, g.normal[2], g.d, tolerance_m, depth.cols, out);
    }
  });
  return mask;
}

void reclaim_vertical_faces(const cv::Mat& depth, cv::Mat& mask, double rel_tol) {
  // Per column: depth of the nearest non-ground pixel above (0 = none or chain broken). The
  // columns are independent: two halves of them at once.
  std::vector<float> face(std::size_t(depth.cols), 0.0f);
  util::parallel_bands(depth.cols, 2, [&](int u0, int u1) {
    for (int v = 0; v < depth.rows; ++v) {
      const float* z = depth.ptr<float>(v);
      uchar* m = mask.ptr<uchar>(v);
      reclaim_row(z, face.data(), rel_tol, u0, u1, m);
    }
  });
}

}  // namespace uav::stereo
