// The map files `sequence` and `fly` write at the end of a run, and the process's peak memory.
#pragma once
#include <string>
#include <vector>

#include "uav/global_map.hpp"
#include "uav/planner.hpp"

namespace uav::cli {

/// Writes DIR/map.png (top view with the vehicle's `track` and the last path when found),
/// DIR/map.ply and DIR/map.bt (OctoMap). Throws Error{Io} naming the file that fails.
void write_map_files(const std::string& dir, const GlobalMap& map,
                     const std::vector<cv::Vec3d>& track, const PlanResult& last_plan);

/// Peak resident set size of this process so far, MiB.
double peak_rss_mb();

}  // namespace uav::cli
