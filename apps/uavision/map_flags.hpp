// The map and planner flags of the commands that fly a map (sequence, fly): --map-max-sigma
// and --goal-tolerance, in a "Map and planner" group.
#pragma once
#include <CLI/CLI.hpp>

#include "uav/global_map.hpp"
#include "uav/planner.hpp"

namespace uav::cli {

/// What the map flags ask for.
struct MapFlags {
  /// --map-max-sigma: points whose depth sigma exceeds this are not map hits, metres; 0 = half
  /// a map cell (GlobalMapParams::max_sigma_m).
  double max_sigma_m = 0;
  /// --goal-tolerance: a blocked goal is replaced by the nearest clear point this close,
  /// metres (PlannerParams::goal_tolerance_m; 0 = never).
  double goal_tolerance_m = 1.0;

  /// Adds the flags to `cmd`; malformed or negative values are CLI11 parse errors (exit 2).
  void add_to(CLI::App* cmd);
  /// Writes the flags into the map's and the planner's parameters.
  void apply(GlobalMapParams& map) const;
  void apply(PlannerParams& planner) const;
};

}  // namespace uav::cli
