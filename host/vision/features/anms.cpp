// anms: suppression radii by a grid nearest-neighbour search over the stronger points.
#include "uav/anms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "uav/error.hpp"

namespace uav {

namespace {

// Points entered so far, bucketed in square cells of side `cell`.
class Grid {
 public:
  Grid(const std::vector<cv::Point2f>& pts, int n_points) : pts_(pts) {
    float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = -x0, y1 = -x0;
    for (const auto& p : pts) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    origin_ = {x0, y0};
    const double w = std::max(1e-3, double(x1 - x0)), h = std::max(1e-3, double(y1 - y0));
    // About two points per cell.
    cell_ = float(std::sqrt(w * h * 2.0 / std::max(n_points, 1)));
    cell_ = std::max(cell_, float(std::max(w, h) / 4096));
    cols_ = std::max(1, int(w / cell_) + 1);
    rows_ = std::max(1, int(h / cell_) + 1);
    cells_.resize(std::size_t(cols_) * rows_);
  }

  void insert(int i) { cells_[index(cell_of(pts_[i]))].push_back(i); }

  // Squared distance from p to the nearest entered point, +inf when none.
  double nearest2(cv::Point2f p) const {
    const cv::Point c = cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    const int max_ring = std::max({c.x, cols_ - 1 - c.x, c.y, rows_ - 1 - c.y});
    for (int k = 0; k <= max_ring; ++k) {
      for (int cy = c.y - k; cy <= c.y + k; ++cy) {
        if (cy < 0 || cy >= rows_) continue;
        const bool edge_row = cy == c.y - k || cy == c.y + k;
        const int step = edge_row ? 1 : 2 * k;
        for (int cx = c.x - k; cx <= c.x + k; cx += std::max(step, 1)) {
          if (cx < 0 || cx >= cols_) continue;
          for (int j : cells_[index({cx, cy})]) {
            const double dx = double(pts_[j].x) - p.x, dy = double(pts_[j].y) - p.y;
            best = std::min(best, dx * dx + dy * dy);
          }
        }
      }
      // Cells of ring k + 1 are at least k cells away from p.
      const double reach = double(k) * cell_;
      if (best <= reach * reach) break;
    }
    return best;
  }

 private:
  cv::Point cell_of(cv::Point2f p) const {
    return {std::clamp(int((p.x - origin_.x) / cell_), 0, cols_ - 1),
            std::clamp(int((p.y - origin_.y) / cell_), 0, rows_ - 1)};
  }
  std::size_t index(cv::Point c) const { return std::size_t(c.y) * cols_ + c.x; }

  const std::vector<cv::Point2f>& pts_;
  cv::Point2f origin_;
  float cell_ = 1;
  int cols_ = 1, rows_ = 1;
  std::vector<std::vector<int>> cells_;
};

void validate(const std::vector<cv::Point2f>& pts, const std::vector<float>& strength, int keep,
              double c_robust) {
  auto fail = [](const std::string& m) { throw Error(ErrorCode::InvalidArgument, "anms: " + m); };
  if (pts.size() != strength.size())
    fail("pts (" + std::to_string(pts.size()) + ") and strength (" +
         std::to_string(strength.size()) + ") differ in size");
  if (keep < 0) fail("keep = " + std::to_string(keep) + " is negative");
  if (!(c_robust > 0 && c_robust <= 1))
    fail("c_robust = " + std::to_string(c_robust) + " is outside (0, 1]");
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!std::isfinite(strength[i]) || !std::isfinite(pts[i].x) || !std::isfinite(pts[i].y))
      fail("point " + std::to_string(i) + " or its strength is not finite");
}

}  // namespace

std::vector<int> anms(const std::vector<cv::Point2f>& pts, const std::vector<float>& strength,
                      int keep, double c_robust) {
  validate(pts, strength, keep, c_robust);
  const int n = int(pts.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return strength[a] > strength[b]; });
  // Process from the strongest down; the points that suppress order[r] (c f_j > f_i) form a
  // prefix of `order` that only grows.
  Grid grid(pts, n);
  std::vector<double> r2(n);
  int entered = 0;
  for (int r = 0; r < n; ++r) {
    const int i = order[r];
    while (entered < n && c_robust * strength[order[entered]] > strength[i])
      grid.insert(order[entered++]);
    r2[r] = grid.nearest2(pts[i]);
  }
  std::vector<int> rank(n);
  std::iota(rank.begin(), rank.end(), 0);
  const int k = std::min(keep, n);
  std::partial_sort(rank.begin(), rank.begin() + k, rank.end(), [&](int a, int b) {
    return r2[a] != r2[b] ? r2[a] > r2[b] : a < b;  // a < b: stronger first, then lower index
  });
  std::vector<int> out(k);
  for (int t = 0; t < k; ++t) out[t] = order[rank[t]];
  return out;
}

}  // namespace uav
