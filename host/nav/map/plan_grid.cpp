// PlanGrid: exact clearance of segments and points against the obstacle squares, segment cost,
// and the sub-cell placement of nodes next to obstacles.
#include "map/plan_grid.hpp"

#include "map/box_clearance.hpp"

namespace uav::map_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr unsigned char kNodeUnknown = 0, kNodeOpen = 1, kNodeBlocked = 2;
constexpr double kHalfDiagonal = 0.70710678118654752;

double dist(cv::Point2d a, cv::Point2d b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

PlanGrid::PlanGrid(PlanBuffers& b, double need)
    : b_(b),
      n_(b.obstacle.rows),
      need_(need),
      d_(b.dist_cells.ptr<float>()),
      cost_(b.cost.ptr<float>()),
      obst_(b.obstacle.ptr<uchar>()) {
  b_.node_state.assign(static_cast<std::size_t>(n_) * n_, kNodeUnknown);
  b_.node_pos.resize(static_cast<std::size_t>(n_) * n_);
}

bool PlanGrid::portion_clear(int c, int r, cv::Point2d p0, cv::Point2d p1, double req) const {
  if (obst_[r * n_ + c]) return false;
  // Clearance is 1-Lipschitz: bounds from the exact value at the centre decide most portions.
  const cv::Point2d o = centre(c, r);
  const double dc = clearance(c, r);
  if (dc - std::max(dist(p0, o), dist(p1, o)) >= req) return true;
  if (dc + std::min(dist(p0, o), dist(p1, o)) < req) return false;
  const int rad = static_cast<int>(req) + 1;
  const double req2 = req * req;
  for (int y = std::max(0, r - rad); y <= std::min(n_ - 1, r + rad); ++y)
    for (int x = std::max(0, c - rad); x <= std::min(n_ - 1, c + rad); ++x)
      if (obst_[y * n_ + x] && segment_square_dist2(p0, p1, x, y) < req2) return false;
  return true;
}

bool PlanGrid::segment_clear(cv::Point2d p, cv::Point2d q, double req) const {
  const cv::Point2d dq = q - p;
  return traverse(p, q, [&](int c, int r, double t0, double t1) {
    return portion_clear(c, r, p + dq * t0, p + dq * t1, req);
  });
}

double PlanGrid::segment_cost(cv::Point2d p, cv::Point2d q) const {
  const double len = dist(p, q);
  double sum = 0;
  const bool ok = traverse(p, q, [&](int c, int r, double t0, double t1) {
    sum += (t1 - t0) * len * cost_[r * n_ + c];
    return std::isfinite(sum);
  });
  return ok ? sum : kInf;
}

bool PlanGrid::segment_cheapest(cv::Point2d p, cv::Point2d q) const {
  return traverse(p, q, [&](int c, int r, double, double) { return cost_[r * n_ + c] <= 1.0f; });
}

int PlanGrid::obstacles_near(int c, int r, double cap, cv::Point* out) const {
  const int rad = static_cast<int>(cap) + 1;
  int count = 0;
  for (int y = std::max(0, r - rad); y <= std::min(n_ - 1, r + rad); ++y)
    for (int x = std::max(0, c - rad); x <= std::min(n_ - 1, c + rad); ++x)
      if (obst_[y * n_ + x]) out[count++] = {x, y};
  return count;
}

double PlanGrid::clearance_among(cv::Point2d p, double cap, const cv::Point* cells,
                                 int count) const {
  double best2 = cap * cap;
  for (int k = 0; k < count; ++k)
    best2 = std::min(best2, point_square_dist2(p.x, p.y, cells[k].x, cells[k].y));
  return std::sqrt(best2);
}

double PlanGrid::point_clearance(cv::Point2d p, double cap) const {
  const int c = static_cast<int>(std::floor(p.x)), r = static_cast<int>(std::floor(p.y));
  if (clearance(c, r) - dist(p, centre(c, r)) >= cap) return cap;
  b_.near_cells.resize(near_cells_cap(cap));
  const int count = obstacles_near(c, r, cap, b_.near_cells.data());
  return clearance_among(p, cap, b_.near_cells.data(), count);
}

double PlanGrid::polyline_clearance(const std::vector<cv::Point2d>& pts) const {
  // Pass 1: an upper bound from the centres; pass 2: exact where the lower bound beats it.
  struct Portion {
    int c, r;
    cv::Point2d p0, p1;
    double lb;
  };
  std::vector<Portion> parts;
  double best = kInf;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const cv::Point2d p = pts[k], dq = pts[k + 1] - pts[k];
    traverse(p, pts[k + 1], [&](int c, int r, double t0, double t1) {
      const cv::Point2d a = p + dq * t0, b = p + dq * t1, o = centre(c, r);
      const double dc = clearance(c, r);
      if (dc >= kFarCells) return true;
      parts.push_back({c, r, a, b, dc - std::max(dist(a, o), dist(b, o))});
      best = std::min(best, dc + std::min(dist(a, o), dist(b, o)));
      return true;
    });
  }
  if (!(best < kInf)) return kInf;
  for (const Portion& pt : parts) {
    if (pt.lb >= best) continue;
    const int rad = static_cast<int>(best) + 1;
    for (int y = std::max(0, pt.r - rad); y <= std::min(n_ - 1, pt.r + rad); ++y)
      for (int x = std::max(0, pt.c - rad); x <= std::min(n_ - 1, pt.c + rad); ++x)
        if (obst_[y * n_ + x])
          best = std::min(best, std::sqrt(segment_square_dist2(pt.p0, pt.p1, x, y)));
  }
  return best;
}

bool PlanGrid::node(int c, int r, cv::Point2d& pos) {
  const int id = r * n_ + c;
  unsigned char& st = b_.node_state[id];
  if (st == kNodeUnknown) {
    cv::Point2d best = centre(c, r);
    st = kNodeBlocked;
    const double dc = clearance(c, r);
    if (!std::isfinite(cost_[id]) || dc < need_ - kHalfDiagonal) {
      // no point of the cell can keep `need`
    } else if (dc >= need_) {
      st = kNodeOpen;
    } else {
      static const double kOff[5] = {-0.45, -0.25, 0.0, 0.25, 0.45};
      // Every point of the pattern lies in cell (c, r): point_clearance's obstacle cells, once.
      const double cap = need_ + 1.0;
      b_.near_cells.resize(near_cells_cap(cap));
      const int count = obstacles_near(c, r, cap, b_.near_cells.data());
      double best_clr = need_;
      for (double oy : kOff)
        for (double ox : kOff) {
          if (dc + std::sqrt(ox * ox + oy * oy) < best_clr) continue;
          const cv::Point2d p = centre(c, r) + cv::Point2d(ox, oy);
          const double clr = dc - dist(p, centre(c, r)) >= cap
                                 ? cap
                                 : clearance_among(p, cap, b_.near_cells.data(), count);
          if (clr >= best_clr) {
            best_clr = clr;
            best = p;
            st = kNodeOpen;
          }
        }
    }
    b_.node_pos[id] = best;
  }
  pos = b_.node_pos[id];
  return st == kNodeOpen;
}

}  // namespace uav::map_detail
