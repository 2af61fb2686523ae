// MapFlags: --map-max-sigma and --goal-tolerance.
#include "map_flags.hpp"

#include <limits>

namespace uav::cli {

void MapFlags::add_to(CLI::App* cmd) {
  const std::string group = "Map and planner";
  cmd->add_option("--map-max-sigma", max_sigma_m,
                  "stereo points whose depth sigma z^2 sigma_d / (f B) exceeds this are not map "
                  "hits, metres (default 0: half a map cell)")
      ->check(CLI::NonNegativeNumber)
      ->group(group);
  cmd->add_option("--goal-tolerance", goal_tolerance_m,
                  "a blocked goal is replaced by the nearest point this close that keeps the "
                  "clearance, metres (default 1.0; 0 = never)")
      ->check(CLI::NonNegativeNumber)
      ->group(group);
}

void MapFlags::apply(GlobalMapParams& map) const {
  map.max_sigma_m = max_sigma_m > 0 ? max_sigma_m : std::numeric_limits<double>::quiet_NaN();
}

void MapFlags::apply(PlannerParams& planner) const {
  planner.goal_tolerance_m = goal_tolerance_m;
}

PlannerParams MapFlags::planner_params(double uav_diameter_m, double margin_m) const {
  PlannerParams pp;
  pp.uav_radius_m = 0.5 * uav_diameter_m;
  pp.margin_m = margin_m;
  pp.clip_goal_to_window = true;
  apply(pp);
  return pp;
}

void FlightMap::observe_ground(const cv::Vec3d& camera, std::optional<double> below_m,
                               const GlobalMapParams& base) {
  if (map_ && base.disparity_sigma_px > 0) map_->set_disparity_sigma(base.disparity_sigma_px);
  if (!below_m) return;
  ground_.add(camera.dot(up_) - *below_m);
  if (map_) {
    map_->set_ground_height(*ground_.value());
    return;
  }
  GlobalMapParams gp = base;
  gp.up = up_;
  gp.ground_height_m = *ground_.value();
  flags_.apply(gp);
  map_ = std::make_unique<GlobalMap>(gp);
}

}  // namespace uav::cli
