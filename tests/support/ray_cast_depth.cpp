// Ray casting for SyntheticScene: per pixel, nearest positive hit over planes and poles.
#include "support/ray_cast_depth.hpp"

#include <cmath>
#include <limits>

namespace uav::testkit {

SyntheticScene& SyntheticScene::plane(cv::Vec3d normal, double d) {
  planes_.push_back({normal, d});
  return *this;
}

SyntheticScene& SyntheticScene::pole(double x, double z, double radius, double y_top,
                                     double y_bottom) {
  poles_.push_back({x, z, radius, y_top, y_bottom});
  return *this;
}

cv::Mat SyntheticScene::render(const Pinhole& cam) const {
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      // Ray X = t * (rx, ry, 1): t is the depth z of the hit.
      const double rx = (u - cam.cx) / cam.fx, ry = (v - cam.cy) / cam.fy;
      double best = std::numeric_limits<double>::infinity();
      for (const Plane& p : planes_) {
        const double denom = p.n[0] * rx + p.n[1] * ry + p.n[2];
        if (std::abs(denom) < 1e-12) continue;
        const double t = -p.d / denom;
        if (t > 0 && t < best) best = t;
      }
      for (const Pole& p : poles_) {
        // |t (rx, 1) - (x, z)|^2 = r^2 in the x-z plane.
        const double a = rx * rx + 1, b = -2 * (rx * p.x + p.z);
        const double c = p.x * p.x + p.z * p.z - p.r * p.r;
        const double disc = b * b - 4 * a * c;
        if (disc < 0) continue;
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        const double y = t * ry;
        if (t > 0 && t < best && y >= p.y_top && y <= p.y_bottom) best = t;
      }
      if (std::isfinite(best)) depth.at<float>(v, u) = static_cast<float>(best);
    }
  return depth;
}

}  // namespace uav::testkit
