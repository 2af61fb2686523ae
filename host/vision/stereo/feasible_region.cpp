// Feasible regions: Euclidean clearance by distance transform (half resolution, conservative).
#include "stereo/feasible_region.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include <vector>
#include "stereo/components.hpp"
#include "stereo/distance_transform.hpp"

namespace uav::stereo {

cv::Vec2d direction_deg(const Pinhole& cam, double u, double v) {
  constexpr double kDeg = 180.0 / CV_PI;
  return {std::atan2(u - cam.cx, cam.fx) * kDeg, std::atan2(cam.cy - v, cam.fy) * kDeg};
}

namespace {

// Source index of each destination index of cv::resize INTER_NEAREST from n to m (taken from
// cv::resize itself, so the half-resolution grid is exactly the one it would use).
const std::vector<int>& nearest_map(int n, int m, std::vector<int>& out) {
  cv::Mat idx(1, n, CV_32SC1), res;
  for (int i = 0; i < n; ++i) idx.at<int>(0, i) = i;
  cv::resize(idx, res, cv::Size(m, 1), 0, 0, cv::INTER_NEAREST);
  out.assign(res.ptr<int>(0), res.ptr<int>(0) + m);
  return out;
}

// Edges of the full-resolution pixels of each of n cells, from the cell of each pixel (`map`
// ascending and onto 0..n-1): cell u covers [edges[u], edges[u + 1]).
void edges_of(const std::vector<int>& map, int n, std::vector<int>& edges) {
  edges.assign(std::size_t(n) + 1, int(map.size()));
  for (int x = int(map.size()) - 1; x >= 0; --x) edges[std::size_t(map[std::size_t(x)])] = x;
  for (int u = 0; u < n; ++u) CV_Assert(edges[std::size_t(u)] < edges[std::size_t(u) + 1]);
}

}  // namespace

std::vector<FeasibleRegion> feasible_regions(const cv::Mat& obstacles, const Pinhole& cam,
                                             double clearance, double band_m,
                                             std::optional<cv::Vec2d>& steer) {
  // Distance to the nearest obstacle pixel or to just outside the image, on a half-resolution
  // grid where a cell is blocked when any of the 2x2 pixels at its nearest-neighbour source
  // pixel is (conservative: distances are at most one pixel short); a full-resolution pixel
  // takes the value of its nearest-neighbour cell. Scratch is reused between calls.
  const int w = obstacles.cols, h = obstacles.rows, hw = (w + 1) / 2, hh = (h + 1) / 2;
  thread_local std::vector<int> fx, fy, bx, by;
  thread_local std::vector<int> xs, ys;
  thread_local cv::Mat open, dist_half, labels;
  thread_local std::vector<Component> comps;
  nearest_map(w, hw, fx);
  nearest_map(h, hh, fy);
  nearest_map(hw, w, bx);
  nearest_map(hh, h, by);
  open.create(hh + 2, hw + 2, CV_8UC1);
  open.setTo(0);
  for (int v = 0; v < hh; ++v) {
    const int y = fy[std::size_t(v)];
    const uchar* r0 = obstacles.ptr<uchar>(y);
    const uchar* r1 = obstacles.ptr<uchar>(std::min(y + 1, h - 1));
    const bool two_rows = y + 1 < h;
    uchar* o = open.ptr<uchar>(v + 1) + 1;
    for (int u = 0; u < hw; ++u) {
      const int x = fx[std::size_t(u)], x1 = std::min(x + 1, w - 1);
      const bool two_cols = x + 1 < w;
      const bool any =
          r0[x] || (two_cols && r0[x1]) || (two_rows && (r1[x] || (two_cols && r1[x1])));
      o[u] = any ? 0 : 255;
    }
  }
  distance_to_zero(open, dist_half);
  const cv::Mat dist = dist_half(cv::Rect(1, 1, hw, hh)) * 2.0 - 1.0;
  const cv::Mat free_half = dist > clearance;
  std::vector<FeasibleRegion> out;
  steer.reset();
  if (cv::countNonZero(free_half) == 0) return out;
  // Full-resolution pixels of each cell: [xs[u], xs[u + 1]) x [ys[v], ys[v + 1]).
  edges_of(bx, hw, xs);
  edges_of(by, hh, ys);
  const int n = connected_components_scaled(free_half, xs, ys, labels, comps);
  // Per region the largest clearance (first in raster order at full resolution = first cell
  // in raster order, at its top-left pixel); overall the free pixel nearest the principal
  // point (smallest (r^2, y, x), as a raster scan with a strict < finds it), skipping cells
  // whose lower bound on r^2 is already larger.
  std::vector<double> best(n, -1.0);
  std::vector<cv::Point> best_at(n);
  auto sq_x = [&](int x) { return (x - cam.cx) * (x - cam.cx); };
  auto sq_y = [&](int y) { return (y - cam.cy) * (y - cam.cy); };
  thread_local std::vector<double> lo_x;
  lo_x.resize(std::size_t(hw));
  for (int u = 0; u < hw; ++u) {
    lo_x[std::size_t(u)] = sq_x(xs[std::size_t(u)]);
    for (int x = xs[std::size_t(u)] + 1; x < xs[std::size_t(u) + 1]; ++x)
      lo_x[std::size_t(u)] = std::min(lo_x[std::size_t(u)], sq_x(x));
  }
  double nearest = 1e300;
  cv::Point nearest_at;
  for (int v = 0; v < hh; ++v) {
    const int* l = labels.ptr<int>(v);
    const float* d = dist.ptr<float>(v);
    const int y0 = ys[std::size_t(v)], y1 = ys[std::size_t(v) + 1];
    double lo_y = sq_y(y0);
    for (int y = y0 + 1; y < y1; ++y) lo_y = std::min(lo_y, sq_y(y));
    for (int u = 0; u < hw; ++u) {
      if (!l[u]) continue;
      if (d[u] > best[l[u]]) {
        best[l[u]] = d[u];
        best_at[l[u]] = {xs[std::size_t(u)], y0};
      }
      if (lo_x[std::size_t(u)] + lo_y > nearest) continue;
      for (int y = y0; y < y1; ++y)
        for (int x = xs[std::size_t(u)]; x < xs[std::size_t(u) + 1]; ++x) {
          const double r2 = (x - cam.cx) * (x - cam.cx) + (y - cam.cy) * (y - cam.cy);
          if (r2 < nearest ||
              (r2 == nearest && (y < nearest_at.y || (y == nearest_at.y && x < nearest_at.x)))) {
            nearest = r2;
            nearest_at = {x, y};
          }
        }
    }
  }
  for (int i = 1; i < n; ++i) {
    FeasibleRegion f;
    f.bbox_px = comps[std::size_t(i)].box;
    f.center_px = cv::Point2d(best_at[i]);
    f.clearance_px = best[i];
    f.direction_deg = direction_deg(cam, f.center_px.x, f.center_px.y);
    f.size_m = {f.bbox_px.width * band_m / cam.fx, f.bbox_px.height * band_m / cam.fy};
    out.push_back(f);
  }
  // Largest clearance first.
  std::sort(out.begin(), out.end(), [](const FeasibleRegion& a, const FeasibleRegion& b) {
    return a.clearance_px > b.clearance_px;
  });
  steer = direction_deg(cam, nearest_at.x, nearest_at.y);
  return out;
}

}  // namespace uav::stereo
