// uav::PathPlanner - safe any-angle paths over a GlobalMap's window.
//
// Obstacles are the map's occupied cells (evidence of an obstacle inside the flight band, see
// uav/global_map.hpp), taken as closed squares of cell_m. Clearance is exact: the Euclidean
// distance from a point to the union of those squares (a separable exact distance transform
// gives it at every cell centre; between centres it is bounded with its 1-Lipschitz property
// and, near the limit, computed exactly against the squares around the segment). A path is
// feasible when every point of every segment keeps clearance >= uav_radius_m + margin_m, so
// the continuous path, not only its cells, respects the inflated obstacles.
//
// Cost of a path = integral of the cost per metre along it,
//   cost/m = 1 + risk_weight * max(0, (safe_clearance_m - clearance) / safe_clearance_m)
//              + (cell unknown ? unknown_penalty : 0),
// (clearance at the cell centre), so the planner keeps away from obstacles when that is cheap
// and treats unseen space as passable but worse than seen-free space.
//
// Search: a straight segment start -> goal is taken when it is feasible and crosses only cells
// of the minimum cost 1; otherwise A* over 8-connected cell nodes (edges checked exactly
// against the clearance), then string pulling: a chain of waypoints is replaced by one straight
// segment when that segment is feasible and not more costly than the chain. The result is an
// any-angle polyline from the start to the goal. A cell's node is its centre or, when the
// centre is inside the inflated zone, the clearest point of a 5 x 5 pattern in the cell that
// is outside it: passages narrower than a cell stay open (e.g. a gap whose clear corridor
// falls between two rows of centres). Cells inside the zone cost as much as its edge.
//
// Goal tolerance: when the goal cannot end the path (inside an obstacle, closer than radius +
// margin to one, or in unknown space that is not passable) the path ends at the nearest point
// within goal_tolerance_m that keeps the clearance and can be reached (a quarter-cell lattice
// around the goal, nearest first): found, goal_reached_exactly = false, and reason says why the
// goal itself was not taken and how far the end lies from it. When no point can be reached,
// the reason names the occupied cells that separate the searched region from the goal (their
// number and world bounding box).
//
// Frames: start, goal and waypoints are world points (the map's world frame, metres). The path
// is planned in the map's horizontal plane; every waypoint lies at the flight height (the
// start's height along up unless flight_height_m is set), the last at the goal's horizontal
// position.
#pragma once
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "uav/global_map.hpp"

namespace uav {

namespace map_detail {
struct PlanBuffers;
}

/// Vehicle size and the cost weights. Metres unless said otherwise.
struct PlannerParams {
  double uav_radius_m = 0.3;      ///< half the vehicle's diameter (> 0)
  double margin_m = 0.2;          ///< safety margin added to the radius (>= 0)
  double safe_clearance_m = 1.0;  ///< clearance beyond which no risk cost (>= radius + margin)
  double risk_weight = 1.0;       ///< w in the cost per metre (>= 0)
  double unknown_penalty = 0.25;  ///< extra cost per metre in unknown cells (>= 0)
  bool unknown_passable = true;   ///< false: unknown cells are blocked
  /// A start closer than radius + margin to an obstacle (not in one) may leave that zone: the
  /// first segment keeps at least the start's own clearance (PlanResult::start_escape). false:
  /// such a start gives "start blocked: clearance ...".
  bool escape_start = true;
  /// A goal outside the map window is replaced by the point where the straight line to it
  /// leaves the window (inset by the clearance and a cell): the path leads towards it
  /// (PlanResult::goal_clipped). false: "goal outside the map window".
  bool clip_goal_to_window = false;
  /// A blocked goal is replaced by the nearest clear, reachable point this close (metres, >= 0;
  /// 0 = never: the blocked goal fails the plan).
  double goal_tolerance_m = 1.0;
  /// World height (p . up) of the waypoints; NaN = the start's.
  double flight_height_m = std::numeric_limits<double>::quiet_NaN();
};

/// What plan() found. When found is false, reason says why and waypoints is empty.
struct PlanResult {
  bool found = false;
  /// "" when found at the goal; otherwise it begins with one of: "start outside the map
  /// window", "goal outside the map window", "start blocked: ...", "goal inside an obstacle",
  /// "goal too close to an obstacle: ...", "goal in unknown space: ...", "no path: goal
  /// unreachable" (then "; blocked by N occupied cells between (x, y, z) and (x, y, z)" when
  /// such cells are found). A path found to a goal tolerance point keeps the goal's reason
  /// followed by "; planned to the nearest clear point, D m from the goal".
  std::string reason;
  /// False when the path ends at a goal tolerance point instead of the goal.
  bool goal_reached_exactly = true;
  /// Where the path ends (world frame, at the flight height); the goal's horizontal position
  /// when goal_reached_exactly.
  cv::Vec3d path_end;
  cv::Vec3d start, goal;             ///< as given, world frame
  std::vector<cv::Vec3d> waypoints;  ///< world frame, start first, goal (or clipped goal) last
  double length_m = 0;               ///< polyline length
  /// Smallest distance of the path to an obstacle square, metres; +inf when the window holds
  /// no obstacle.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double cost = 0;   ///< integral of the cost per metre (metres of cost)
  int expanded = 0;  ///< A* nodes expanded (0 for a straight path)
  /// The start was inside the inflated zone and the first segment leads out of it (its
  /// clearance, and min_clearance_m, may be below radius + margin, never below the start's).
  bool start_escape = false;
  /// The goal was outside the window; the path ends where the line to it leaves the window.
  bool goal_clipped = false;
};

/// path.json (contracts/path.schema.json): found, waypoints [[x, y, z], ...], start, goal,
/// length_m, min_clearance_m (omitted when infinite), reason (when not found, or found short of
/// the goal); extra fields: cost, goal_reached_exactly and path_end (when found), start_escape
/// and goal_clipped (when true). indent < 0 gives one line.
std::string path_json(const PlanResult& result, int indent = 2);

/// Plans on a GlobalMap. Keeps its buffers between calls (plan every frame without
/// allocating); single-threaded object, movable, not copyable.
class PathPlanner {
 public:
  /// Throws Error{InvalidArgument} naming the parameter when `params` is out of range.
  explicit PathPlanner(const PlannerParams& params = {});
  ~PathPlanner();
  PathPlanner(PathPlanner&&) noexcept;
  PathPlanner& operator=(PathPlanner&&) noexcept;

  /// Plans from `start_world` to `goal_world` over `map`'s current window. Never throws for
  /// an unreachable or blocked goal (found = false with a reason); throws
  /// Error{InvalidArgument} for non-finite points.
  PlanResult plan(const GlobalMap& map, const cv::Vec3d& start_world, const cv::Vec3d& goal_world);

  const PlannerParams& params() const { return params_; }
  /// radius + margin, metres.
  double required_clearance_m() const { return params_.uav_radius_m + params_.margin_m; }
  /// Of the last plan(): CV_32FC1 clearance of every cell centre in metres (+inf when the
  /// window has no obstacle), layout of map.window_origin().
  const cv::Mat& clearance_m() const;
  /// Of the last plan(): CV_32FC1 cost per metre of every cell (+inf: unknown and not
  /// passable; cells inside the inflated zone cost as much as its edge).
  const cv::Mat& cost_per_m() const;

 private:
  PlannerParams params_;
  std::unique_ptr<map_detail::PlanBuffers> buf_;
};

/// One-shot convenience: PathPlanner(params).plan(map, start, goal).
PlanResult plan_path(const GlobalMap& map, const cv::Vec3d& start_world,
                     const cv::Vec3d& goal_world, const PlannerParams& params = {});

}  // namespace uav
