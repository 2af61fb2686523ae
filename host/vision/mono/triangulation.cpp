// Linear two-view triangulation (inhomogeneous DLT) refined by Gauss-Newton on the reprojection
// error.
#include "uav/triangulation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "uav/error.hpp"

namespace uav {

const char* to_string(TriangulationStatus s) noexcept {
  switch (s) {
    case TriangulationStatus::Ok:
      return "ok";
    case TriangulationStatus::BehindCamera:
      return "behind camera";
    case TriangulationStatus::LowParallax:
      return "low parallax";
    case TriangulationStatus::Reprojection:
      return "reprojection error";
    case TriangulationStatus::TooFar:
      return "too far";
    case TriangulationStatus::Uncertain:
      return "depth uncertain";
    case TriangulationStatus::Degenerate:
      return "degenerate";
  }
  return "?";
}

namespace {

using Mat34 = Eigen::Matrix<double, 3, 4>;

// Normalised image coordinates (undistorted, K removed).
std::vector<Eigen::Vector2d> normalise(const PinholeCamera& cam,
                                       const std::vector<cv::Point2f>& px) {
  std::vector<Eigen::Vector2d> out(px.size());
  if (px.empty()) return out;
  std::vector<cv::Point2f> n;
  cv::undistortPoints(px, n, cv::Mat(cam.K), cam.D.empty() ? cv::noArray() : cam.D);
  for (std::size_t i = 0; i < n.size(); ++i) out[i] = {n[i].x, n[i].y};
  return out;
}

Eigen::Vector3d dlt(const Mat34& Pa, const Mat34& Pb, const Eigen::Vector2d& a,
                    const Eigen::Vector2d& b, bool& ok) {
  Eigen::Matrix4d A;
  A.row(0) = a.x() * Pa.row(2) - Pa.row(0);
  A.row(1) = a.y() * Pa.row(2) - Pa.row(1);
  A.row(2) = b.x() * Pb.row(2) - Pb.row(0);
  A.row(3) = b.y() * Pb.row(2) - Pb.row(1);
  // A (X, 1) = 0 in least squares: the 3 x 3 normal equations of the inhomogeneous form (the
  // Gauss-Newton refinement that follows takes it to the reprojection optimum); a point at
  // infinity makes them singular.
  const Eigen::Matrix<double, 4, 3> A3 = A.leftCols<3>();
  const Eigen::Matrix3d M = A3.transpose() * A3;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(M);
  const Eigen::Vector3d X = ldlt.solve(-A3.transpose() * A.col(3));
  ok = ldlt.info() == Eigen::Success && ldlt.isPositive() && X.allFinite() &&
       std::abs(ldlt.vectorD().minCoeff()) > 1e-12 * std::max(1.0, M.norm());
  return ok ? X : Eigen::Vector3d::Zero();
}

// Gauss-Newton on the normalised reprojection residuals of both views.
void refine(const Eigen::Isometry3d& wa, const Eigen::Isometry3d& wb, const Eigen::Vector2d& a,
            const Eigen::Vector2d& b, Eigen::Vector3d& X, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 4, 3> J;
    Eigen::Vector4d r;
    int row = 0;
    for (const auto* v : {&wa, &wb}) {
      const Eigen::Vector3d c = (*v) * X;
      if (c.z() <= 1e-9) return;
      const Eigen::Vector2d obs = (v == &wa) ? a : b;
      r.segment<2>(row) = Eigen::Vector2d(c.x() / c.z(), c.y() / c.z()) - obs;
      Eigen::Matrix<double, 2, 3> dp;
      dp << 1 / c.z(), 0, -c.x() / (c.z() * c.z()), 0, 1 / c.z(), -c.y() / (c.z() * c.z());
      J.block<2, 3>(row, 0) = dp * v->linear();
      row += 2;
    }
    const Eigen::Vector3d step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
    if (!step.allFinite()) return;
    X += step;
    if (step.norm() < 1e-10 * std::max(1.0, X.norm())) return;
  }
}

}  // namespace

std::vector<TriangulatedPoint> triangulate_points(const PinholeCamera& cam,
                                                  const Eigen::Isometry3d& pose_a,
                                                  const Eigen::Isometry3d& pose_b,
                                                  const std::vector<cv::Point2f>& a,
                                                  const std::vector<cv::Point2f>& b,
                                                  const TriangulationParams& p) {
  if (a.size() != b.size())
    throw Error(ErrorCode::InvalidArgument, "triangulate_points: point lists differ in length");
  if (!pose_a.matrix().allFinite() || !pose_b.matrix().allFinite())
    throw Error(ErrorCode::InvalidArgument, "triangulate_points: poses must be finite");
  const double baseline = (pose_a.translation() - pose_b.translation()).norm();
  if (baseline < 1e-6)
    throw Error(ErrorCode::InvalidArgument,
                "triangulate_points: the two camera centres coincide (no baseline, depth cannot "
                "be recovered)");
  // World -> camera transforms; results are expressed in camera B.
  const Eigen::Isometry3d wb = pose_b.inverse();
  const Eigen::Isometry3d a_in_b = wb * pose_a;  // camera A -> camera B
  const Eigen::Isometry3d b_to_a = a_in_b.inverse();
  const Mat34 Pa = b_to_a.matrix().topRows<3>();  // X_b -> camera A
  const Mat34 Pb = Eigen::Isometry3d::Identity().matrix().topRows<3>();
  const Eigen::Vector3d ca = a_in_b.translation();  // centre of A in B's frame
  const double fx = cam.K(0, 0), fy = cam.K(1, 1);
  const auto na = normalise(cam, a), nb = normalise(cam, b);
  std::vector<TriangulatedPoint> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    TriangulatedPoint& t = out[i];
    bool ok = false;
    Eigen::Vector3d X = dlt(Pa, Pb, na[i], nb[i], ok);
    if (!ok || !X.allFinite()) continue;
    refine(b_to_a, Eigen::Isometry3d::Identity(), na[i], nb[i], X, p.refine_iterations);
    const Eigen::Vector3d xa = b_to_a * X;
    t.point = {X.x(), X.y(), X.z()};
    const Eigen::Vector3d ra = (X - ca).normalized(), rb = X.normalized();
    t.parallax_deg = std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)) * 180.0 / M_PI;
    if (xa.z() < p.min_depth_m || X.z() < p.min_depth_m) {
      t.status = TriangulationStatus::BehindCamera;
      continue;
    }
    const double ea =
        std::hypot((xa.x() / xa.z() - na[i].x()) * fx, (xa.y() / xa.z() - na[i].y()) * fy);
    const double eb =
        std::hypot((X.x() / X.z() - nb[i].x()) * fx, (X.y() / X.z() - nb[i].y()) * fy);
    t.reprojection_px = std::max(ea, eb);
    // Moving X along B's ray by dz / z = ds moves its image in A by J (R_ab X) ds pixels.
    const Eigen::Vector3d v = b_to_a.linear() * X;
    const double du = fx * (v.x() - xa.x() / xa.z() * v.z()) / xa.z();
    const double dv = fy * (v.y() - xa.y() / xa.z() * v.z()) / xa.z();
    const double px_per_unit = std::hypot(du, dv);
    t.depth_uncertainty = px_per_unit > 0 ? 1.0 / px_per_unit : 1e300;
    if (t.parallax_deg < p.min_parallax_deg)
      t.status = TriangulationStatus::LowParallax;
    else if (t.reprojection_px > p.max_reprojection_px)
      t.status = TriangulationStatus::Reprojection;
    else if (X.z() > p.max_depth_m)
      t.status = TriangulationStatus::TooFar;
    else if (t.depth_uncertainty > p.max_depth_uncertainty)
      t.status = TriangulationStatus::Uncertain;
    else
      t.status = TriangulationStatus::Ok;
  }
  return out;
}

}  // namespace uav
