#include "stereo/surface_planes.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "stereo/depth_labels.hpp"

namespace uav::stereo {

namespace {

/// Normal equations of d = a x + b y + c over a set of pixels, as plain moment sums (one
/// multiply-add each per pixel).
struct PlaneSums {
  double n = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, sd = 0, sud = 0, svd = 0;
  void add(double u, double v, double d) {
    n += 1;
    su += u;
    sv += v;
    suu += u * u;
    suv += u * v;
    svv += v * v;
    sd += d;
    sud += u * d;
    svd += v * d;
  }
  bool solve(Eigen::Vector3d& plane) const {
    if (n < 3) return false;
    Eigen::Matrix3d ata;
    ata << suu, suv, su, suv, svv, sv, su, sv, n;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
    plane = ldlt.solve(Eigen::Vector3d(sud, svd, sd));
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
  const float fb = float(focal_baseline), tol = float(step_px);
  auto near = [&](float za, float zb) { return std::abs(fb / za - fb / zb) <= tol; };
  const cv::Rect all(0, 0, depth.cols, depth.rows);
  cv::Mat labels;
  std::vector<int> parent;
  label_depth_segments(cv::Mat(), depth, all, all, std::numeric_limits<float>::infinity(), near,
                       labels, parent);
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
  const double band = p.inlier_sigmas * p.sigma_px;
  const double far_d = p.max_disparity_sigmas * p.sigma_px;
  // A surface whose every disparity lies past far_d + band can replace no depth: it is left
  // out of the later passes (near surfaces are most of a frame's pixels).
  std::vector<char> wanted(count_n, 1);
  auto pass = [&](auto&& visit) {
    for (int y = 0; y < depth.rows; ++y) {
      const float* z = depth.ptr<float>(y);
      const int* l = labels.ptr<int>(y);
      const double v = (y - cy) * s;
      for (int x = 0; x < depth.cols; ++x)
        if (l[x] > 0 && wanted[std::size_t(l[x])] && z[x] > 0)
          visit(l[x], (x - cx) * s, v, fb / z[x], x, y);
    }
  };
  std::vector<PlaneSums> all(count_n);
  std::vector<double> farthest(count_n, std::numeric_limits<double>::infinity());  // min d
  pass([&](int l, double u, double v, double d, int, int) {
    all[std::size_t(l)].add(u, v, d);
    farthest[std::size_t(l)] = std::min(farthest[std::size_t(l)], d);
  });
  std::vector<Fit> first(count_n);
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    wanted[i] = all[i].n >= p.min_pixels && farthest[i] <= far_d + band;
    if (wanted[i]) wanted[i] = first[i].ok = all[i].solve(first[i].plane);
  }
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
    wanted[i] = second[i].ok;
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
  for (std::size_t i = 0; i < count_n; ++i) wanted[i] = accept[i];
  if (!refit) return 0;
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
