// The planner's per-plan grid: clearance and cost fields of the map window, exact segment
// checks against the obstacle squares, and the cell nodes the search moves between.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "map/box_clearance.hpp"

namespace uav::map_detail {

/// Buffers a PathPlanner keeps between plans.
struct PlanBuffers {
  cv::Mat obstacle, known;    // CV_8UC1 window views of the map
  cv::Mat dist_cells;         // CV_32FC1 clearance of cell centres, cells
  cv::Mat clearance_m, cost;  // CV_32FC1 clearance in metres, cost per metre
  std::vector<float> g;       // A*: cost so far (cells + 1 for the goal)
  std::vector<int> parent;
  std::vector<unsigned char> state;
  std::vector<std::pair<float, int>> open;  // min-heap on f
  std::vector<unsigned char> node_state;    // PlanGrid::node cache
  std::vector<cv::Point2d> node_pos;
  std::vector<cv::Point> near_cells;  // PlanGrid::point_clearance's obstacle cells
  DistanceScratch distance;           // box_distance_transform's buffers
};

/// Geometry of one plan in window-cell coordinates: cell (c, r) covers [c, c+1) x [r, r+1);
/// obstacle cells are closed unit squares. Distances are in cells.
class PlanGrid {
 public:
  /// `need`: required clearance. The fields in `b` (obstacle, dist_cells, cost) must be filled;
  /// the node cache is reset.
  PlanGrid(PlanBuffers& b, double need);

  int size() const { return n_; }
  double need() const { return need_; }
  bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < n_ && r < n_; }
  /// Clearance of cell (c, r)'s centre (kFarCells without obstacles).
  float clearance(int c, int r) const { return d_[r * n_ + c]; }
  float cost(int id) const { return cost_[id]; }
  bool obstacle(int id) const { return obst_[id] != 0; }
  static cv::Point2d centre(int c, int r) { return {c + 0.5, r + 0.5}; }

  /// Visits the cells the segment p-q crosses, with the parameter range [t0, t1] of the
  /// segment inside each: f(c, r, t0, t1) -> bool (false stops). False when stopped or when
  /// the segment leaves the window.
  template <typename F>
  bool traverse(cv::Point2d p, cv::Point2d q, F&& f) const;

  /// Every point of p-q keeps clearance >= req (exact against the obstacle squares).
  bool segment_clear(cv::Point2d p, cv::Point2d q, double req) const;
  bool segment_clear(cv::Point2d p, cv::Point2d q) const { return segment_clear(p, q, need_); }
  /// Integral of the cost per metre along p-q (cells); +inf through a cell of infinite cost
  /// or out of the window.
  double segment_cost(cv::Point2d p, cv::Point2d q) const;
  /// p-q crosses only cells of cost 1 (the minimum).
  bool segment_cheapest(cv::Point2d p, cv::Point2d q) const;
  /// Exact clearance of point p, capped at `cap`.
  double point_clearance(cv::Point2d p, double cap) const;
  /// Exact smallest clearance along a polyline; +inf without obstacles.
  double polyline_clearance(const std::vector<cv::Point2d>& pts) const;

  /// The node of cell (c, r): its centre when that keeps `need`, else the clearest point of a
  /// 5 x 5 pattern inside the cell that does; false when there is none (or the cell's cost is
  /// infinite). Cached.
  bool node(int c, int r, cv::Point2d& pos);
  /// Position of an already computed node.
  cv::Point2d node_pos(int id) const { return b_.node_pos[id]; }

 private:
  bool portion_clear(int c, int r, cv::Point2d p0, cv::Point2d p1, double req) const;
  /// Cells of the square that point_clearance(p, cap) searches around cell (c, r).
  static std::size_t near_cells_cap(double cap) {
    const std::size_t side = 2 * static_cast<std::size_t>(cap) + 3;
    return side * side;
  }
  /// The obstacle cells of that square, into `out` (near_cells_cap(cap) long); their count.
  int obstacles_near(int c, int r, double cap, cv::Point* out) const;
  /// sqrt(min(cap^2, squared distance from p to the nearest of `cells`)).
  double clearance_among(cv::Point2d p, double cap, const cv::Point* cells, int count) const;

  PlanBuffers& b_;
  int n_;
  double need_;
  const float* d_;
  const float* cost_;
  const uchar* obst_;
};

template <typename F>
bool PlanGrid::traverse(cv::Point2d p, cv::Point2d q, F&& f) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double du = q.x - p.x, dv = q.y - p.y;
  int c = static_cast<int>(std::floor(p.x)), r = static_cast<int>(std::floor(p.y));
  const int ec = static_cast<int>(std::floor(q.x)), er = static_cast<int>(std::floor(q.y));
  const int sc = du > 0 ? 1 : -1, sr = dv > 0 ? 1 : -1;
  double tc = du > 0 ? (c + 1 - p.x) / du : du < 0 ? (c - p.x) / du : kInf;
  double tr = dv > 0 ? (r + 1 - p.y) / dv : dv < 0 ? (r - p.y) / dv : kInf;
  const double dc = du != 0 ? 1 / std::abs(du) : kInf, dr = dv != 0 ? 1 / std::abs(dv) : kInf;
  double t = 0;
  for (int guard = 0; guard < 4 * n_ + 4; ++guard) {
    if (!inside(c, r)) return false;
    const double tn = std::min({tc, tr, 1.0});
    if (!f(c, r, t, tn)) return false;
    if (tn >= 1.0 || (c == ec && r == er)) return true;
    if (tc < tr) {
      c += sc;
      tc += dc;
    } else {
      r += sr;
      tr += dr;
    }
    t = tn;
  }
  return true;
}

}  // namespace uav::map_detail
