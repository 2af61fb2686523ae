// Accumulates 3-D points into the azimuth sectors of an obstacle fan (shared by the depth,
// point-cloud and, later, grid front ends of obstacle_distance).
#pragma once
#include <vector>

#include "uav/obstacle_distance.hpp"

namespace uav::detail {

/// Where the fan lies: element i covers [first_edge + i * increment, first_edge + (i+1) *
/// increment) degrees of azimuth; elements 0 .. in_view-1 are inside the view.
struct FanLayout {
  double first_edge_deg = 0;
  double increment_deg = 1;
  int in_view = 0;
  double azimuth_offset_deg = 0;  ///< added to the reported angle_offset only
};

/// The fan for a view spanning [left_deg, right_deg] of azimuth with the params' increment
/// (automatic or given). Throws Error{InvalidArgument} (naming `op`) when the parameters are
/// invalid or 72 elements do not cover the view.
FanLayout fan_layout(const char* op, double left_deg, double right_deg,
                     const ObstacleDistanceParams& p);

/// Collects the min_points nearest ranges of each in-view sector.
class SectorAccumulator {
 public:
  SectorAccumulator(const FanLayout& fan, const ObstacleDistanceParams& p);

  /// A point in the camera frame: ground test, rotation to level, then add_level_point.
  void add_camera_point(double x, double y, double z) {
    if (has_ground_ && gn_[0] * x + gn_[1] * y + gn_[2] * z + gd_ < margin_) return;
    add_level_point(r_[0] * x + r_[1] * y + r_[2] * z, r_[3] * x + r_[4] * y + r_[5] * z,
                    r_[6] * x + r_[7] * y + r_[8] * z);
  }

  /// A point in the level frame (x right, y down, z forward; no ground test).
  void add_level_point(double x, double y, double z);

  /// The fan: values per element as documented in obstacle_distance.hpp.
  ObstacleDistance finish() const;

 private:
  FanLayout fan_;
  double band_, max_range_sq_, min_range_m_;
  int k_;
  double r_[9];
  bool has_ground_ = false;
  double gn_[3] = {0, 0, 0}, gd_ = 0, margin_ = 0;
  std::uint16_t min_cm_, max_cm_;
  std::vector<std::vector<float>> nearest_;  ///< per sector: max-heap of the k nearest ranges
};

}  // namespace uav::detail
