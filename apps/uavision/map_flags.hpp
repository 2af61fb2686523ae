// The map and planner flags of the commands that fly a map (sequence, fly): --map-max-sigma
// and --goal-tolerance, in a "Map and planner" group.
#pragma once
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>

#include "uav/global_map.hpp"
#include "uav/ground_height.hpp"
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
  /// The planner of a flight: a UAV of `uav_diameter_m` with `margin_m`, the goal clipped to the
  /// map's window, these flags applied.
  PlannerParams planner_params(double uav_diameter_m, double margin_m) const;
};

/// The map of a flight (sequence, fly): made at the first frame whose ground plane is known,
/// its ground height then the median of the recent frames' planes (GroundHeightFilter), never
/// assumed.
class FlightMap {
 public:
  FlightMap(const MapFlags& flags, const cv::Vec3d& up) : flags_(flags), up_(up) {}
  /// One frame's ground: the camera at `camera` (world) measured the ground `below_m` under it
  /// (unset: no plane this frame). A map made now starts from `base` (stereo_map_params for
  /// stereo points, with the frame's disparity sigma) with the flags applied; a map made before
  /// takes base's disparity sigma for this frame's points.
  void observe_ground(const cv::Vec3d& camera, std::optional<double> below_m,
                      const GlobalMapParams& base);
  GlobalMap* map() { return map_.get(); }
  const GlobalMap* map() const { return map_.get(); }
  const GroundHeightFilter& ground() const { return ground_; }

 private:
  MapFlags flags_;
  cv::Vec3d up_;
  GroundHeightFilter ground_;
  std::unique_ptr<GlobalMap> map_;
};

}  // namespace uav::cli
