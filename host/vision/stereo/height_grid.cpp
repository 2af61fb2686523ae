// Height grid from the frame's 3-D points.
#include "stereo/height_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace uav::stereo {

namespace {
constexpr double kBin = 0.1;       // histogram bin, metres
constexpr int kBins = 40;          // 0 .. 4 m above ground
constexpr double kOccupied = 0.3;  // metres above ground
}  // namespace

GridSummary height_grid(const std::vector<cv::Point3f>& points, const std::optional<GroundPlane>& g,
                        double cell_m, double max_range_m) {
  GridSummary s;
  s.cell_m = cell_m;
  // Ground frame: up = plane normal; forward = camera z projected onto the plane.
  cv::Vec3d up = g ? g->normal : cv::Vec3d(0, -1, 0);
  double d = 0;
  if (g) {
    d = g->d;
  } else if (!points.empty()) {
    std::vector<float> ys;
    for (auto& p : points) ys.push_back(p.y);
    const std::size_t k = std::size_t(0.98 * (ys.size() - 1));
    std::nth_element(ys.begin(), ys.begin() + k, ys.end());
    d = ys[k];  // height = d - y: the lowest 2 % of points are at 0
  }
  cv::Vec3d fwd = cv::Vec3d(0, 0, 1) - up * up[2];
  fwd = fwd / std::max(1e-9, cv::norm(fwd));
  const cv::Vec3d right = up.cross(fwd) * -1.0;  // x right when up = -y, fwd = +z
  // Ground-frame coordinates of the points in range (reused between calls: no page faults).
  thread_local std::vector<std::array<double, 3>> cells;  // x, z, height
  thread_local std::vector<int> cell_of, first;
  thread_local std::vector<std::uint8_t> bins;
  cells.clear();
  double xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300;
  for (auto& p : points) {
    const cv::Vec3d q(p.x, p.y, p.z);
    if (cv::norm(q) > max_range_m) continue;
    const double x = right.dot(q), z = fwd.dot(q), h = up.dot(q) + d;
    cells.push_back({x, z, h});
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  if (cells.empty()) {
    s.size = {0, 0};
    s.height_m = cv::Mat(0, 0, CV_32FC1);
    s.risk = cv::Mat(0, 0, CV_32FC1);
    return s;
  }
  s.origin_m = {std::floor(xmin / cell_m) * cell_m, std::floor(zmin / cell_m) * cell_m};
  const int nx = int((xmax - s.origin_m[0]) / cell_m) + 1;
  const int nz = int((zmax - s.origin_m[1]) / cell_m) + 1;
  s.size = {nx, nz};
  // Counting sort of the points' height bins by cell: first[c] .. first[c + 1] are cell c's.
  const std::size_t ncells = std::size_t(nx) * nz;
  cell_of.resize(cells.size());
  first.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    const int ix = std::min(nx - 1, int((c[0] - s.origin_m[0]) / cell_m));
    const int iz = std::min(nz - 1, int((c[1] - s.origin_m[1]) / cell_m));
    cell_of[i] = iz * nx + ix;
    ++first[std::size_t(cell_of[i]) + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) first[c + 1] += first[c];
  bins.resize(cells.size());
  {
    thread_local std::vector<int> fill;
    fill.assign(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < cells.size(); ++i)
      bins[std::size_t(fill[std::size_t(cell_of[i])]++)] =
          std::uint8_t(std::clamp(int(cells[i][2] / kBin), 0, kBins - 1));
  }
  s.height_m = cv::Mat(nz, nx, CV_32FC1, cv::Scalar(std::nanf("")));
  s.risk = cv::Mat(nz, nx, CV_32FC1, cv::Scalar(0));
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t c = std::size_t(iz) * nx + ix;
      const int total = first[c + 1] - first[c];
      if (total == 0) continue;
      std::array<int, kBins> h{};
      for (int i = first[c]; i < first[c + 1]; ++i) h[bins[std::size_t(i)]]++;
      const int need = std::max(3, int(std::ceil(0.1 * total)));
      int top = -1;
      for (int b = kBins - 1; b >= 0 && top < 0; --b)
        if (h[b] >= need) top = b;
      if (top < 0) continue;  // too few points to say
      const double height = (top + 1) * kBin;
      s.height_m.at<float>(iz, ix) = float(height);
      const double cx = s.origin_m[0] + (ix + 0.5) * cell_m,
                   cz = s.origin_m[1] + (iz + 0.5) * cell_m;
      const double dist = std::hypot(cx, cz);
      s.risk.at<float>(iz, ix) =
          float(std::min(1.0, height / 1.5) * (1.0 - 0.8 * std::min(1.0, dist / max_range_m)));
      if (height > kOccupied) ++s.occupied_cells;
    }
  return s;
}

}  // namespace uav::stereo
