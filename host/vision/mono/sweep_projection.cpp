// project_at_depth: the undistorted case as one loop over the ray arrays (vectorised in its
// SIMD clones: the same operations per ray as the scalar code), the distorted one through
// cv::projectPoints.
#include "mono/sweep_projection.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "fallback/simd_clones.hpp"

namespace uav::mono {

namespace {

constexpr double kMinFront = 0.05;  // m in front of PREV's camera

struct Pinhole {
  double fx, fy, cx, cy;
};

struct Rays {
  const double *x, *y, *z;
};

// Ray i at depth z projected by k: (qx, qy), (-1, -1) less than kMinFront in front.
inline __attribute__((always_inline)) void project_one(Rays r, int i, double z, const cv::Vec3d& t,
                                                       Pinhole k, float& qx, float& qy) {
  const double px = r.x[i] * z + t[0], py = r.y[i] * z + t[1], pz = r.z[i] * z + t[2];
  const double iz = 1.0 / pz;
  const bool front = !(pz < kMinFront);
  qx = front ? float(k.fx * px * iz + k.cx) : -1.0f;
  qy = front ? float(k.fy * py * iz + k.cy) : -1.0f;
}

// The offset of the pixel nearest to q in an image of cols x rows, `step` a row; -1 outside.
inline __attribute__((always_inline)) int pixel_offset(float qx, float qy, int cols, int rows,
                                                       int step) {
  const int x = int(std::floor(qx + 0.5f)), y = int(std::floor(qy + 0.5f));
  return x < 0 || y < 0 || x >= cols || y >= rows ? -1 : y * step + x;
}

UAV_SIMD_CLONES void project_pinhole(Rays r, int n, double z, const cv::Vec3d& t, Pinhole k,
                                     float* qx, float* qy) {
  for (int i = 0; i < n; ++i) project_one(r, i, z, t, k, qx[i], qy[i]);
}

UAV_SIMD_CLONES void pixels_pinhole(Rays r, int n, double z, const cv::Vec3d& t, Pinhole k,
                                    int cols, int rows, int step, int* offset) {
  for (int i = 0; i < n; ++i) {
    float qx, qy;
    project_one(r, i, z, t, k, qx, qy);
    offset[i] = pixel_offset(qx, qy, cols, rows, step);
  }
}

Pinhole pinhole(const PinholeCamera& cam) {
  return {cam.K(0, 0), cam.K(1, 1), cam.K(0, 2), cam.K(1, 2)};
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
    project_pinhole({rays.x.data(), rays.y.data(), rays.z.data()}, int(n), z, t, pinhole(cam),
                    qx.data(), qy.data());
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

void pixels_at_depth(const TurnedRays& rays, double z, const cv::Vec3d& t, const PinholeCamera& cam,
                     cv::Size size, int step, std::vector<int>& offset) {
  const std::size_t n = rays.size();
  offset.resize(n);
  if (cam.D.empty()) {
    pixels_pinhole({rays.x.data(), rays.y.data(), rays.z.data()}, int(n), z, t, pinhole(cam),
                   size.width, size.height, step, offset.data());
    return;
  }
  std::vector<float> qx, qy;
  project_at_depth(rays, z, t, cam, qx, qy);
  for (std::size_t i = 0; i < n; ++i)
    offset[i] = pixel_offset(qx[i], qy[i], size.width, size.height, step);
}

}  // namespace uav::mono
