// project_at_depth: the undistorted case as one loop over the ray arrays (vectorised in its
// SIMD clones: the same operations per ray as the scalar code), the distorted one through
// cv::projectPoints.
#include "mono/sweep_projection.hpp"

#include <opencv2/calib3d.hpp>

#include "fallback/simd_clones.hpp"

namespace uav::mono {

namespace {

constexpr double kMinFront = 0.05;  // m in front of PREV's camera

struct Pinhole {
  double fx, fy, cx, cy;
};

UAV_SIMD_CLONES void project_pinhole(const double* rx, const double* ry, const double* rz, int n,
                                     double z, double tx, double ty, double tz, Pinhole k,
                                     float* qx, float* qy) {
  for (int i = 0; i < n; ++i) {
    const double px = rx[i] * z + tx, py = ry[i] * z + ty, pz = rz[i] * z + tz;
    const double iz = 1.0 / pz;
    const bool front = !(pz < kMinFront);
    qx[i] = front ? float(k.fx * px * iz + k.cx) : -1.0f;
    qy[i] = front ? float(k.fy * py * iz + k.cy) : -1.0f;
  }
}

}  // namespace

TurnedRays turned_rays(const std::vector<cv::Point3d>& rays, const cv::Matx33d& R) {
  TurnedRays out;
  out.x.resize(rays.size());
  out.y.resize(rays.size());
  out.z.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const cv::Vec3d v = R * cv::Vec3d(rays[i].x, rays[i].y, 1.0);
    out.x[i] = v[0];
    out.y[i] = v[1];
    out.z[i] = v[2];
  }
  return out;
}

void project_at_depth(const TurnedRays& rays, double z, const cv::Vec3d& t,
                      const PinholeCamera& cam, std::vector<float>& qx, std::vector<float>& qy) {
  const std::size_t n = rays.size();
  qx.resize(n);
  qy.resize(n);
  if (n == 0) return;
  if (cam.D.empty()) {
    project_pinhole(rays.x.data(), rays.y.data(), rays.z.data(), int(n), z, t[0], t[1], t[2],
                    {cam.K(0, 0), cam.K(1, 1), cam.K(0, 2), cam.K(1, 2)}, qx.data(), qy.data());
    return;
  }
  std::vector<cv::Point3d> X(n);
  for (std::size_t i = 0; i < n; ++i)
    X[i] = {rays.x[i] * z + t[0], rays.y[i] * z + t[1], rays.z[i] * z + t[2]};
  std::vector<cv::Point2d> q;  // projectPoints gives the depth of its input points
  cv::projectPoints(X, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K), cam.D, q);
  for (std::size_t i = 0; i < n; ++i) {
    const bool front = !(X[i].z < kMinFront);
    qx[i] = front ? float(q[i].x) : -1.0f;
    qy[i] = front ? float(q[i].y) : -1.0f;
  }
}

}  // namespace uav::mono
