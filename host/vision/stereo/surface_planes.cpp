#include "stereo/surface_planes.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace uav::stereo {

namespace {

/// Normal equations of d = a x + b y + c over a set of pixels.
struct PlaneSums {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  double n = 0;
  void add(double x, double y, double d) {
    const Eigen::Vector3d a(x, y, 1);
    ata += a * a.transpose();
    atb += a * d;
    n += 1;
  }
  bool solve(Eigen::Vector3d& plane) const {
    if (n < 3) return false;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
    plane = ldlt.solve(atb);
    return plane.allFinite();
  }
};

struct Fit {
  Eigen::Vector3d plane = Eigen::Vector3d::Zero();
  bool ok = false;
};

}  // namespace

cv::Mat plane_segments(const cv::Mat& depth, double focal_baseline, double step_px) {
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat labels(depth.size(), CV_32SC1, cv::Scalar(0));
  std::vector<int> parent(1, 0);
  auto find = [&](int i) {
    while (parent[std::size_t(i)] != i)
      i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    return i;
  };
  const float fb = float(focal_baseline), tol = float(step_px);
  auto near = [&](float za, float zb) { return std::abs(fb / za - fb / zb) <= tol; };
  for (int y = 0; y < depth.rows; ++y) {
    const float* z = depth.ptr<float>(y);
    const float* zu = y > 0 ? depth.ptr<float>(y - 1) : nullptr;
    int* l = labels.ptr<int>(y);
    const int* lu = y > 0 ? labels.ptr<int>(y - 1) : nullptr;
    for (int x = 0; x < depth.cols; ++x) {
      if (!(z[x] > 0)) continue;
      const int a = (x > 0 && l[x - 1] && near(z[x], z[x - 1])) ? find(l[x - 1]) : 0;
      const int b = (lu && lu[x] && near(z[x], zu[x])) ? find(lu[x]) : 0;
      if (!a && !b) {
        parent.push_back(int(parent.size()));
        l[x] = int(parent.size()) - 1;
      } else if (a && b && a != b) {
        parent[std::size_t(std::max(a, b))] = std::min(a, b);
        l[x] = std::min(a, b);
      } else {
        l[x] = a ? a : b;
      }
    }
  }
  std::vector<int> remap(parent.size(), 0);
  int n = 0;
  for (std::size_t i = 1; i < parent.size(); ++i)
    if (find(int(i)) == int(i)) remap[i] = ++n;
  for (int y = 0; y < depth.rows; ++y) {
    int* l = labels.ptr<int>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (l[x]) l[x] = remap[std::size_t(find(l[x]))];
  }
  return labels;
}

int refit_surface_planes(cv::Mat& depth, const cv::Mat& labels, const SurfacePlaneParams& p) {
  CV_Assert(depth.type() == CV_32FC1 && labels.type() == CV_32SC1 && depth.size() == labels.size());
  if (!(p.focal_baseline > 0)) return 0;
  double max_label = 0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  const int n = int(max_label) + 1;
  if (n <= 1) return 0;
  const std::size_t count_n = std::size_t(n);
  // Coordinates about the image centre, in units of the half width: a well-conditioned fit.
  const double cx = 0.5 * depth.cols, cy = 0.5 * depth.rows, s = 2.0 / depth.cols;
  const double fb = p.focal_baseline;
  auto pass = [&](auto&& visit) {
    for (int y = 0; y < depth.rows; ++y) {
      const float* z = depth.ptr<float>(y);
      const int* l = labels.ptr<int>(y);
      for (int x = 0; x < depth.cols; ++x)
        if (l[x] > 0 && z[x] > 0) visit(l[x], (x - cx) * s, (y - cy) * s, fb / z[x], x, y);
    }
  };
  std::vector<PlaneSums> all(count_n);
  pass([&](int l, double u, double v, double d, int, int) { all[std::size_t(l)].add(u, v, d); });
  std::vector<Fit> first(count_n);
  for (int l = 1; l < n; ++l)
    if (all[std::size_t(l)].n >= p.min_pixels)
      first[std::size_t(l)].ok = all[std::size_t(l)].solve(first[std::size_t(l)].plane);
  const double band = p.inlier_sigmas * p.sigma_px;
  auto residual = [](const Eigen::Vector3d& q, double u, double v, double d) {
    return d - (q[0] * u + q[1] * v + q[2]);
  };
  std::vector<PlaneSums> in(count_n);
  pass([&](int l, double u, double v, double d, int, int) {
    const Fit& f = first[std::size_t(l)];
    if (f.ok && std::abs(residual(f.plane, u, v, d)) <= band) in[std::size_t(l)].add(u, v, d);
  });
  std::vector<Fit> second(count_n);
  std::vector<double> sq(count_n, 0.0), count(count_n, 0.0);
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    if (first[i].ok && in[i].n >= p.min_inliers * all[i].n)
      second[i].ok = in[i].solve(second[i].plane);
  }
  pass([&](int l, double u, double v, double d, int, int) {
    const Fit& f = second[std::size_t(l)];
    if (!f.ok) return;
    const double r = residual(f.plane, u, v, d);
    if (std::abs(r) <= band) {
      sq[std::size_t(l)] += r * r;
      count[std::size_t(l)] += 1;
    }
  });
  int refit = 0;
  std::vector<bool> accept(count_n, false);
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    if (!second[i].ok || count[i] < p.min_inliers * all[i].n) continue;
    if (std::sqrt(sq[i] / count[i]) > p.max_rms_sigmas * p.sigma_px) continue;
    accept[i] = true;
    ++refit;
  }
  if (!refit) return 0;
  const double far_d = p.max_disparity_sigmas * p.sigma_px;
  pass([&](int l, double u, double v, double d, int x, int y) {
    const Fit& f = second[std::size_t(l)];
    if (!accept[std::size_t(l)]) return;
    const double plane_d = f.plane[0] * u + f.plane[1] * v + f.plane[2];
    if (std::abs(d - plane_d) <= band && plane_d > 0 && plane_d <= far_d)
      depth.at<float>(y, x) = float(fb / plane_d);
  });
  return refit;
}

}  // namespace uav::stereo
