// Match selection (ratio test, mutual check) and two-view helpers (Sampson distance,
// fundamental matrix from camera-to-world poses).
#include "uav/match_select.hpp"

#include <cmath>
#include <string>

#include "uav/error.hpp"

namespace uav {

std::vector<Match> ratio_test(const std::vector<KnnMatch>& knn, float ratio) {
  if (!(ratio > 0.0f && ratio <= 1.0f))
    throw Error(ErrorCode::InvalidArgument,
                "ratio_test: ratio = " + std::to_string(ratio) + " is outside (0, 1]");
  std::vector<Match> kept;
  for (const KnnMatch& m : knn) {
    if (m.best < 0) continue;
    if (m.second < 0 || m.best_dist < ratio * m.second_dist)
      kept.push_back(Match{m.query, m.best, m.best_dist});
  }
  return kept;
}

std::vector<Match> mutual_check(const std::vector<Match>& a_to_b,
                                const std::vector<KnnMatch>& b_to_a) {
  std::vector<Match> kept;
  for (const Match& m : a_to_b) {
    if (m.train < 0 || m.train >= int(b_to_a.size()))
      throw Error(ErrorCode::InvalidArgument, "mutual_check: a_to_b train row " +
                                                  std::to_string(m.train) + " is outside b_to_a (" +
                                                  std::to_string(b_to_a.size()) + " rows)");
    if (b_to_a[m.train].best == m.query) kept.push_back(m);
  }
  return kept;
}

float sampson_distance(const cv::Matx33f& F, cv::Point2f a, cv::Point2f b) {
  const cv::Matx33d f(F);
  const cv::Vec3d xa(a.x, a.y, 1.0), xb(b.x, b.y, 1.0);
  const cv::Vec3d fa = f * xa, ftb = f.t() * xb;
  const double e = xb.dot(fa);
  const double den = fa[0] * fa[0] + fa[1] * fa[1] + ftb[0] * ftb[0] + ftb[1] * ftb[1];
  if (den <= 0) return e == 0 ? 0.0f : INFINITY;
  return float(std::abs(e) / std::sqrt(den));
}

cv::Matx33f fundamental_from_poses(const cv::Matx33d& K, const cv::Matx33d& R_wc_a,
                                   const cv::Vec3d& t_wc_a, const cv::Matx33d& R_wc_b,
                                   const cv::Vec3d& t_wc_b) {
  const double det = cv::determinant(K);
  if (!std::isfinite(det) || std::abs(det) < 1e-12)
    throw Error(ErrorCode::InvalidArgument, "fundamental_from_poses: K is singular");
  const cv::Matx33d R = R_wc_b.t() * R_wc_a;
  const cv::Vec3d t = R_wc_b.t() * (t_wc_a - t_wc_b);
  if (cv::norm(t) <= 1e-12 * (1.0 + cv::norm(t_wc_a) + cv::norm(t_wc_b)))
    throw Error(ErrorCode::InvalidArgument,
                "fundamental_from_poses: the camera centres coincide (no epipolar geometry)");
  const cv::Matx33d tx(0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0);
  const cv::Matx33d Kinv = K.inv();
  const cv::Matx33d F = Kinv.t() * (tx * R) * Kinv;
  return cv::Matx33f(F * (1.0 / cv::norm(F)));
}

}  // namespace uav
