// What the planner does with a goal it cannot end at: the nearest clear points within the goal
// tolerance, whether an A* search that failed reached near them, and the occupied cells that
// separate the searched region from the goal.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "map/plan_grid.hpp"

namespace uav::map_detail {

/// Points within `tol` cells of `g` (a lattice of a quarter cell, and `g` itself) that lie in
/// the window, outside the obstacle squares, keep clearance >= grid.need() and, when
/// `need_known`, lie in known cells (b.known); nearest to `g` first.
std::vector<cv::Point2d> goal_candidates(const PlanGrid& grid, const PlanBuffers& b, cv::Point2d g,
                                         double tol, bool need_known);

/// After a failed A* (b.state holds its closed nodes): some closed node within one cell of `e`
/// has a feasible straight segment to it, so a search to `e` succeeds.
bool reachable_from_searched(const PlanGrid& grid, const PlanBuffers& b, cv::Point2d e);

/// Occupied cells between the region a failed A* searched and `g`: obstacle cells within
/// `reach` cells of both a closed node and the cells 8-connected to g's cell through cells that
/// are neither obstacles nor closed. `box` is their bounding box in window cells.
struct BlockingCells {
  int count = 0;
  cv::Rect box;
};
BlockingCells blocking_cells(const PlanBuffers& b, cv::Point2d g, int reach);

}  // namespace uav::map_detail
