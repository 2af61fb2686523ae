#include "stereo/surface_planes.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fallback/simd_clones.hpp"
#include "stereo/depth_labels.hpp"
#include "util/parallel.hpp"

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
  PlaneSums operator+(const PlaneSums& o) const {
    return {n + o.n,     su + o.su, sv + o.sv,   suu + o.suu, suv + o.suv,
            svv + o.svv, sd + o.sd, sud + o.sud, svd + o.svd};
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

/// d[x] = fb / z[x] over n pixels, in the type of d (no branch: in vectors).
UAV_SIMD_CLONES void divide_row(float fb, const float* z, int n, float* d) {
  for (int x = 0; x < n; ++x) d[x] = fb / z[x];
}
UAV_SIMD_CLONES void divide_row(double fb, const float* z, int n, double* d) {
  for (int x = 0; x < n; ++x) d[x] = fb / double(z[x]);
}

struct Fit {
  Eigen::Vector3d plane = Eigen::Vector3d::Zero();
  bool ok = false;
};

}  // namespace

cv::Mat plane_segments(const cv::Mat& depth, double focal_baseline, double step_px) {
  CV_Assert(depth.type() == CV_32FC1);
  const float fb = float(focal_baseline), tol = float(step_px);
  // Labelled on the disparities, each divided once (the join compares up to two neighbours).
  thread_local cv::Mat disparity;
  disparity.create(depth.size(), CV_32FC1);
  for (int y = 0; y < depth.rows; ++y) {
    const float* z = depth.ptr<float>(y);
    float* d = disparity.ptr<float>(y);
    // An invalid depth (0) becomes an infinite disparity, which the labelling leaves out as
    // it left out the depth.
    divide_row(fb, z, depth.cols, d);
  }
  auto near = [&](float da, float db) { return std::abs(da - db) <= tol; };
  const cv::Rect all(0, 0, depth.cols, depth.rows);
  cv::Mat labels;
  std::vector<int> parent;
  label_depth_segments(cv::Mat(), disparity, all, all, std::numeric_limits<float>::infinity(), near,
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
  // The disparities, divided once for the passes below, and the row runs of the surfaces,
  // over two row bands. (Scratch of this thread, named by references: the bands and tasks
  // below run on other threads too.)
  struct Run {
    int y, x0, x1, label;
  };
  thread_local cv::Mat disparity_kept;
  thread_local std::vector<Run> row_runs_kept, lower_runs_kept;
  cv::Mat& disparity = disparity_kept;
  std::vector<Run>& row_runs = row_runs_kept;
  std::vector<Run>& lower_runs = lower_runs_kept;
  disparity.create(depth.size(), CV_64FC1);
  row_runs.clear();
  lower_runs.clear();
  util::parallel_bands(depth.rows, 2, [&](int y0, int y1) {
    std::vector<Run>& out = y0 == 0 ? row_runs : lower_runs;
    for (int y = y0; y < y1; ++y) {
      const float* z = depth.ptr<float>(y);
      double* d = disparity.ptr<double>(y);
      // Read only where z > 0.
      divide_row(fb, z, depth.cols, d);
      // Runs of one surface's valid depths (z > 0): the passes below read no other pixel.
      const int* l = labels.ptr<int>(y);
      for (int x = 0; x < depth.cols;) {
        const int lab = l[x];
        if (lab <= 0 || !(z[x] > 0)) {
          ++x;
          continue;
        }
        int xe = x + 1;
        while (xe < depth.cols && l[xe] == lab && z[xe] > 0) ++xe;
        out.push_back({y, x, xe, lab});
        x = xe;
      }
    }
  });
  row_runs.insert(row_runs.end(), lower_runs.begin(), lower_runs.end());
  // Each pass visits the row runs of one wanted surface: a surface's sums stay in registers
  // over a run, added pixel by pixel in raster order as a per-pixel loop would.
  // Sizes and farthest depths first (no division: the smallest disparity is fb over the
  // largest depth), then the moment sums of the surfaces that can change a depth only.
  std::vector<int> pixels(count_n, 0);
  std::vector<float> deepest(count_n, 0.0f);
  for (const Run& r : row_runs) {
    const float* z = depth.ptr<float>(r.y);
    float m = deepest[std::size_t(r.label)];
    for (int x = r.x0; x < r.x1; ++x) m = std::max(m, z[x]);
    pixels[std::size_t(r.label)] += r.x1 - r.x0;
    deepest[std::size_t(r.label)] = m;
  }
  // A surface whose every disparity lies past far_d + band can replace no depth: it is left
  // out of the later passes (near surfaces are most of a frame's pixels).
  std::vector<char> wanted(count_n, 0);
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    wanted[i] = pixels[i] >= p.min_pixels && fb / double(deepest[i]) <= far_d + band;
  }
  // The passes below run over the upper and the lower half of the rows at once: each of a
  // surface's sums is the upper half's plus the lower half's, each added in raster order, on
  // one thread or two alike (a frame's largest surface is most of the work).
  const std::size_t mid =
      std::size_t(std::partition_point(row_runs.begin(), row_runs.end(),
                                       [&](const Run& r) { return 2 * r.y < depth.rows; }) -
                  row_runs.begin());
  auto halves = [&](auto&& visit) {
    util::parallel_bands(2, 2, [&](int h0, int h1) {
      for (int h = h0; h < h1; ++h)
        for (std::size_t k = h == 0 ? 0 : mid, e = h == 0 ? mid : row_runs.size(); k < e; ++k) {
          const Run& r = row_runs[k];
          if (wanted[std::size_t(r.label)])
            visit(h, std::size_t(r.label), r.y, (r.y - cy) * s, r.x0, r.x1,
                  disparity.ptr<double>(r.y));
        }
    });
  };
  // Each column's u, computed once for the passes.
  std::vector<double> u_of_column(std::size_t(depth.cols));
  for (int x = 0; x < depth.cols; ++x) u_of_column[std::size_t(x)] = (x - cx) * s;
  const double* const us = u_of_column.data();
  std::vector<PlaneSums> all_h[2] = {std::vector<PlaneSums>(count_n),
                                     std::vector<PlaneSums>(count_n)};
  halves([&](int h, std::size_t i, int, double v, int x0, int x1, const double* d) {
    PlaneSums acc = all_h[h][i];
    for (int x = x0; x < x1; ++x) acc.add(us[x], v, d[x]);
    all_h[h][i] = acc;
  });
  std::vector<PlaneSums> all(count_n);
  std::vector<Fit> first(count_n), second(count_n);
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    if (!wanted[i]) continue;
    all[i] = all_h[0][i] + all_h[1][i];
    wanted[i] = first[i].ok = all[i].solve(first[i].plane);
  }
  auto residual = [](const Eigen::Vector3d& q, double u, double v, double d) {
    return d - (q[0] * u + q[1] * v + q[2]);
  };
  std::vector<PlaneSums> in_h[2] = {std::vector<PlaneSums>(count_n),
                                    std::vector<PlaneSums>(count_n)};
  halves([&](int h, std::size_t i, int, double v, int x0, int x1, const double* d) {
    const Eigen::Vector3d q = first[i].plane;
    PlaneSums acc = in_h[h][i];
    for (int x = x0; x < x1; ++x) {
      const double u = us[x];
      if (std::abs(residual(q, u, v, d[x])) <= band) acc.add(u, v, d[x]);
    }
    in_h[h][i] = acc;
  });
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    if (!wanted[i]) continue;
    const PlaneSums in = in_h[0][i] + in_h[1][i];
    if (in.n >= p.min_inliers * all[i].n) second[i].ok = in.solve(second[i].plane);
    wanted[i] = second[i].ok;
  }
  std::vector<double> sq_h[2] = {std::vector<double>(count_n, 0.0),
                                 std::vector<double>(count_n, 0.0)};
  std::vector<double> count_h[2] = {std::vector<double>(count_n, 0.0),
                                    std::vector<double>(count_n, 0.0)};
  halves([&](int h, std::size_t i, int, double v, int x0, int x1, const double* d) {
    const Eigen::Vector3d q = second[i].plane;
    double sqa = sq_h[h][i], ca = count_h[h][i];
    for (int x = x0; x < x1; ++x) {
      const double r = residual(q, us[x], v, d[x]);
      if (std::abs(r) <= band) {
        sqa += r * r;
        ca += 1;
      }
    }
    sq_h[h][i] = sqa;
    count_h[h][i] = ca;
  });
  int refit = 0;
  for (int l = 1; l < n; ++l) {
    const std::size_t i = std::size_t(l);
    if (!wanted[i]) continue;
    const double sq = sq_h[0][i] + sq_h[1][i], count = count_h[0][i] + count_h[1][i];
    wanted[i] =
        count >= p.min_inliers * all[i].n && std::sqrt(sq / count) <= p.max_rms_sigmas * p.sigma_px;
    refit += wanted[i];
  }
  if (!refit) return 0;
  halves([&](int, std::size_t i, int y, double v, int x0, int x1, const double* d) {
    const Eigen::Vector3d q = second[i].plane;
    float* z = depth.ptr<float>(y);
    for (int x = x0; x < x1; ++x) {
      const double plane_d = q[0] * us[x] + q[1] * v + q[2];
      if (std::abs(d[x] - plane_d) <= band && plane_d > 0 && plane_d <= far_d)
        z[x] = float(fb / plane_d);
    }
  });
  return refit;
}

}  // namespace uav::stereo
