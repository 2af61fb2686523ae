// PathPlanner: cost and clearance fields, A* over the cell nodes and cost-aware string pulling.
#include "uav/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "map/box_clearance.hpp"
#include "map/goal_tolerance.hpp"
#include "map/plan_grid.hpp"
#include "uav/error.hpp"

namespace uav {

namespace {

using map_detail::PlanBuffers;
using map_detail::PlanGrid;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr unsigned char kNew = 0, kOpen = 1, kClosed = 2;

void validate(const PlannerParams& p) {
  auto bad = [](const char* what) {
    throw Error(ErrorCode::InvalidArgument, std::string("PathPlanner: ") + what);
  };
  if (!(p.uav_radius_m > 0) || !std::isfinite(p.uav_radius_m)) bad("uav_radius_m must be > 0");
  if (!(p.margin_m >= 0) || !std::isfinite(p.margin_m)) bad("margin_m must be >= 0");
  if (!(p.safe_clearance_m >= p.uav_radius_m + p.margin_m) || !std::isfinite(p.safe_clearance_m))
    bad("safe_clearance_m must be >= uav_radius_m + margin_m");
  if (!(p.risk_weight >= 0) || !std::isfinite(p.risk_weight)) bad("risk_weight must be >= 0");
  if (!(p.unknown_penalty >= 0) || !std::isfinite(p.unknown_penalty))
    bad("unknown_penalty must be >= 0");
  if (!(p.goal_tolerance_m >= 0) || !std::isfinite(p.goal_tolerance_m))
    bad("goal_tolerance_m must be >= 0");
  if (std::isinf(p.flight_height_m)) bad("flight_height_m must be finite or NaN");
}

std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f m", v);
  return b;
}

std::string point_text(const cv::Vec3d& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.2f, %.2f, %.2f)", p[0], p[1], p[2]);
  return b;
}

double dist(cv::Point2d a, cv::Point2d b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

/// A* over the 8-connected cell nodes from s to g. The first edges (from s) need clearance
/// `start_req` only (an escaping start) and are searched in growing rings up to `seed_rings`.
/// Fills `chain` (s, nodes..., g) with the cumulative costs; false when g is unreachable.
bool astar(PlanGrid& grid, PlanBuffers& b, cv::Point2d s, cv::Point2d g, double start_req,
           int seed_rings, std::vector<cv::Point2d>& chain, std::vector<double>& cum,
           int& expanded) {
  const int n = grid.size(), cells = n * n, goal_id = cells;
  const double need = grid.need();
  b.g.assign(cells + 1, std::numeric_limits<float>::infinity());
  b.parent.assign(cells + 1, -1);
  b.state.assign(cells + 1, kNew);
  b.open.clear();
  const int gc = static_cast<int>(std::floor(g.x)), gr = static_cast<int>(std::floor(g.y));
  auto heuristic = [&](cv::Point2d p) {  // octile distance x the minimum cost 1
    const double dx = std::abs(p.x - g.x), dy = std::abs(p.y - g.y);
    return std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy);
  };
  const auto later = std::greater<std::pair<float, int>>();
  auto relax = [&](int id, double cost_to, int from, double h) {
    if (cost_to < b.g[id]) {
      b.g[id] = static_cast<float>(cost_to);
      b.parent[id] = from;
      b.state[id] = kOpen;
      b.open.emplace_back(static_cast<float>(cost_to + h), id);
      std::push_heap(b.open.begin(), b.open.end(), later);
    }
  };
  const int sc = static_cast<int>(std::floor(s.x)), sr = static_cast<int>(std::floor(s.y));
  bool seeded = false;
  for (int ring = 1; ring <= seed_rings && !seeded; ++ring)
    for (int y = sr - ring; y <= sr + ring; ++y)
      for (int x = sc - ring; x <= sc + ring; ++x) {
        if (ring > 1 && std::max(std::abs(x - sc), std::abs(y - sr)) != ring) continue;
        cv::Point2d o;
        if (!grid.inside(x, y) || !grid.node(x, y, o) || !grid.segment_clear(s, o, start_req))
          continue;
        relax(y * n + x, grid.segment_cost(s, o), -1, heuristic(o));
        seeded = true;
      }
  static const int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  expanded = 0;
  while (!b.open.empty()) {
    std::pop_heap(b.open.begin(), b.open.end(), later);
    const int id = b.open.back().second;
    b.open.pop_back();
    if (b.state[id] == kClosed) continue;
    b.state[id] = kClosed;
    if (id == goal_id) break;
    ++expanded;
    const int c = id % n, r = id / n;
    const double gu = b.g[id];
    const cv::Point2d pu = grid.node_pos(id);
    const float du = grid.clearance(c, r), cu = grid.cost(id);
    if (std::abs(c - gc) <= 1 && std::abs(r - gr) <= 1 && grid.segment_clear(pu, g))
      relax(goal_id, gu + grid.segment_cost(pu, g), id, 0);
    for (int k = 0; k < 8; ++k) {
      const int x = c + kDc[k], y = r + kDr[k];
      if (!grid.inside(x, y)) continue;
      const int v = y * n + x;
      cv::Point2d pv;
      if (b.state[v] == kClosed || !grid.node(x, y, pv)) continue;
      const double len = dist(pu, pv);
      const double step = len * 0.5 * (cu + grid.cost(v));
      if (gu + step >= b.g[v]) continue;
      // Between two centres every point is within len / 2 of one of them (1-Lipschitz).
      const double dv = grid.clearance(x, y);
      const bool fast = du >= need && dv >= need && std::min<double>(du, dv) - 0.5 * len >= need;
      if (!fast && !grid.segment_clear(pu, pv)) continue;
      relax(v, gu + step, id, heuristic(pv));
    }
  }
  if (b.state[goal_id] != kClosed) return false;
  std::vector<int> ids;
  for (int id = b.parent[goal_id]; id >= 0; id = b.parent[id]) ids.push_back(id);
  std::reverse(ids.begin(), ids.end());
  chain.assign(1, s);
  cum.assign(1, 0.0);
  for (int id : ids) {
    chain.push_back(grid.node_pos(id));
    cum.push_back(b.g[id]);
  }
  chain.push_back(g);
  cum.push_back(b.g[goal_id]);
  return true;
}

/// Cost-aware string pulling of an A* chain: from each kept point, the farthest later point
/// reachable by a feasible straight segment not more costly than the chain between them. The
/// first segment keeps `start_req`.
std::vector<cv::Point2d> pull(const PlanGrid& grid, const std::vector<cv::Point2d>& chain,
                              const std::vector<double>& cum, double start_req) {
  const std::size_t m = chain.size();
  std::vector<cv::Point2d> out{chain[0]};
  auto clear = [&](std::size_t i, std::size_t j) {
    return grid.segment_clear(chain[i], chain[j], i == 0 ? start_req : grid.need());
  };
  auto cheap = [&](std::size_t i, std::size_t j) {
    return grid.segment_cost(chain[i], chain[j]) <= cum[j] - cum[i] + 1e-6;
  };
  std::size_t i = 0;
  while (i + 1 < m) {
    std::size_t best = i + 1;
    if (i + 2 < m && clear(i, m - 1) && cheap(i, m - 1)) {
      best = m - 1;
    } else {
      for (std::size_t j = i + 2; j + 1 < m; ++j) {
        if (!clear(i, j)) break;
        if (cheap(i, j)) best = j;
      }
    }
    out.push_back(chain[best]);
    i = best;
  }
  return out;
}

}  // namespace

PathPlanner::PathPlanner(const PlannerParams& params)
    : params_(params), buf_(std::make_unique<PlanBuffers>()) {
  validate(params_);
}
PathPlanner::~PathPlanner() = default;
PathPlanner::PathPlanner(PathPlanner&&) noexcept = default;
PathPlanner& PathPlanner::operator=(PathPlanner&&) noexcept = default;

const cv::Mat& PathPlanner::clearance_m() const {
  return buf_->clearance_m;
}
const cv::Mat& PathPlanner::cost_per_m() const {
  return buf_->cost;
}

PlanResult PathPlanner::plan(const GlobalMap& map, const cv::Vec3d& start_world,
                             const cv::Vec3d& goal_world) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(start_world[k]) || !std::isfinite(goal_world[k]))
      throw Error(ErrorCode::InvalidArgument, "PathPlanner::plan: start and goal must be finite");
  PlanResult res;
  res.start = start_world;
  res.goal = goal_world;
  const int n = map.window_cells();
  const double cell = map.params().cell_m;
  const cv::Point org = map.window_origin();

  // Fields: obstacles, exact clearance, cost per metre.
  PlanBuffers& b = *buf_;
  b.obstacle = map.occupied_mask();
  b.known = map.known_mask();
  map_detail::box_distance_transform(b.obstacle, b.dist_cells, b.distance);
  b.clearance_m.create(n, n, CV_32FC1);
  b.cost.create(n, n, CV_32FC1);
  const double need = required_clearance_m() / cell;
  const double safe = params_.safe_clearance_m, risk_floor = required_clearance_m();
  for (int r = 0; r < n; ++r) {
    const float* dc = b.dist_cells.ptr<float>(r);
    const uchar* kn = b.known.ptr<uchar>(r);
    float* cm = b.clearance_m.ptr<float>(r);
    float* co = b.cost.ptr<float>(r);
    for (int c = 0; c < n; ++c) {
      const bool far = dc[c] >= map_detail::kFarCells;
      const double clr = far ? kInf : dc[c] * cell;
      cm[c] = static_cast<float>(clr);
      // Cells whose centre is inside the inflated zone cost as much as its edge: their nodes
      // may move to a clear point, and an escaping start's first segment crosses them.
      const double risk_clr = std::max(clr, risk_floor);
      // 1 + risk_weight max(0, (safe - risk_clr) / safe), without the division where it is 0.
      double k = 1;
      if (risk_clr < safe) k += params_.risk_weight * ((safe - risk_clr) / safe);
      if (!kn[c]) k += params_.unknown_penalty;
      const bool blocked = !kn[c] && !params_.unknown_passable;
      co[c] = blocked ? std::numeric_limits<float>::infinity() : static_cast<float>(k);
    }
  }

  PlanGrid grid(b, need);
  auto to_cells = [&](const cv::Vec3d& w) {
    const cv::Vec2d p = map.to_plane(w);
    return cv::Point2d(p[0] / cell - org.x, p[1] / cell - org.y);
  };
  const cv::Point2d s = to_cells(start_world);
  cv::Point2d g = to_cells(goal_world);
  auto in_window = [&](cv::Point2d p) { return p.x >= 0 && p.y >= 0 && p.x < n && p.y < n; };
  auto fail = [&](std::string why) {
    res.found = false;
    res.reason = std::move(why);
    return res;
  };
  if (!in_window(s)) return fail("start outside the map window");
  if (!in_window(g) && params_.clip_goal_to_window) {
    // Where start -> goal leaves the window shrunk by the clearance and a cell.
    const double lo = std::min(need + 1, 0.5 * n), hi = n - lo;
    double t = 1;
    for (int k = 0; k < 2; ++k) {
      const double from = k ? s.y : s.x, d = k ? g.y - s.y : g.x - s.x;
      if (d > 0 && from + d > hi) t = std::min(t, (hi - from) / d);
      if (d < 0 && from + d < lo) t = std::min(t, (lo - from) / d);
    }
    g = s + (g - s) * std::max(0.0, t);
    res.goal_clipped = true;
  }
  if (!in_window(g)) return fail("goal outside the map window");
  auto cell_at = [&](cv::Point2d p) {
    return static_cast<int>(std::floor(p.y)) * n + static_cast<int>(std::floor(p.x));
  };
  const std::string req = metres(required_clearance_m());
  if (b.obstacle.data[cell_at(s)]) return fail("start blocked: inside an obstacle");
  const double s_clr = grid.point_clearance(s, need);
  const std::string s_why =
      "start blocked: clearance " + metres(s_clr * cell) + " < " + req + " required";
  if (s_clr < need && !params_.escape_start) return fail(s_why);
  // An escaping start: its first segment keeps at least the start's own clearance.
  const double start_req = std::min(need, s_clr * (1 - 1e-9));
  const int seed_rings = static_cast<int>(std::ceil(need)) + 2;
  if (!params_.unknown_passable && !b.known.data[cell_at(s)])
    return fail("start blocked: in unknown space (unknown cells not passable)");
  const double h = (std::isnan(params_.flight_height_m) ? start_world.dot(map.axis_up())
                                                        : params_.flight_height_m) -
                   map.params().ground_height_m;  // waypoint height above the ground
  // The goal, or when it cannot end the path, the tolerance points nearest it.
  std::string goal_why;
  if (b.obstacle.data[cell_at(g)]) {
    goal_why = "goal inside an obstacle";
  } else if (const double g_clr = grid.point_clearance(g, need); g_clr < need) {
    goal_why = "goal too close to an obstacle: clearance " + metres(g_clr * cell) + " < " + req +
               " required";
  } else if (!params_.unknown_passable && !b.known.data[cell_at(g)]) {
    goal_why = "goal in unknown space: unknown cells not passable";
  }
  std::vector<cv::Point2d> ends{g};
  if (!goal_why.empty()) {
    ends = params_.goal_tolerance_m > 0
               ? map_detail::goal_candidates(grid, b, g, params_.goal_tolerance_m / cell,
                                             !params_.unknown_passable)
               : std::vector<cv::Point2d>{};
    if (ends.empty())
      return fail(params_.goal_tolerance_m > 0
                      ? goal_why + "; no point within " + metres(params_.goal_tolerance_m) +
                            " of it keeps " + req
                      : goal_why);
  }

  // A search to the nearest end; when it fails, the nearest other end next to what it
  // searched (at most one more search).
  std::vector<cv::Point2d> path;
  cv::Point2d end = ends.front();
  for (int attempt = 0; attempt < 2 && path.empty(); ++attempt) {
    if (grid.segment_clear(s, end) && grid.segment_cheapest(s, end)) {
      path = {s, end};
      break;
    }
    std::vector<cv::Point2d> chain;
    std::vector<double> cum;
    if (astar(grid, b, s, end, start_req, seed_rings, chain, cum, res.expanded)) {
      path = pull(grid, chain, cum, start_req);
      break;
    }
    if (s_clr < need) return fail(s_why + " and no way out of it");
    const auto next = std::find_if(ends.begin() + 1, ends.end(), [&](cv::Point2d e) {
      return map_detail::reachable_from_searched(grid, b, e);
    });
    if (attempt == 0 && next != ends.end()) {
      end = *next;
      continue;
    }
    std::string why = goal_why.empty() ? "no path: goal unreachable"
                                       : goal_why + "; no path to a clear point near it";
    const map_detail::BlockingCells bc =
        map_detail::blocking_cells(b, end, static_cast<int>(std::ceil(need)) + 1);
    if (bc.count > 0) {
      auto corner = [&](int c, int r) {
        return map.to_world({(c + org.x) * cell, (r + org.y) * cell}, h);
      };
      why += "; blocked by " + std::to_string(bc.count) + " occupied cells between " +
             point_text(corner(bc.box.x, bc.box.y)) + " and " +
             point_text(corner(bc.box.x + bc.box.width, bc.box.y + bc.box.height));
    }
    return fail(why);
  }
  if (end != g) {
    res.goal_reached_exactly = false;
    res.reason = goal_why + "; planned to the nearest clear point, " + metres(dist(end, g) * cell) +
                 " from the goal";
  }
  res.start_escape = s_clr < need;
  res.found = true;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const cv::Vec2d plane((path[k].x + org.x) * cell, (path[k].y + org.y) * cell);
    res.waypoints.push_back(map.to_world(plane, h));
    if (k > 0) {
      res.length_m += dist(path[k - 1], path[k]) * cell;
      res.cost += grid.segment_cost(path[k - 1], path[k]) * cell;
    }
  }
  res.path_end = res.waypoints.back();
  const double mc = grid.polyline_clearance(path);
  res.min_clearance_m = mc < kInf ? mc * cell : kInf;
  return res;
}

PlanResult plan_path(const GlobalMap& map, const cv::Vec3d& start_world,
                     const cv::Vec3d& goal_world, const PlannerParams& params) {
  PathPlanner planner(params);
  return planner.plan(map, start_world, goal_world);
}

}  // namespace uav
