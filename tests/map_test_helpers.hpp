// Helpers of the GlobalMap / planner tests: surveys of a synthetic course through integrate().
#pragma once
#include <cmath>

#include "support/synthetic_course.hpp"
#include "uav/global_map.hpp"

namespace uav::testkit {

/// `views` frames from cameras on a circle of `radius` around `centre` at `height`, each
/// looking at the centre (1 m above ground), integrated with stamps from `stamp` on; then the
/// window is recentred on the centre.
inline void survey(GlobalMap& map, const Course& course, cv::Point2d centre, double radius,
                   int views, double& stamp, const RenderCamera& cam = {}, double height = 1.5) {
  constexpr double kTwoPi = 6.283185307179586;
  for (int k = 0; k < views; ++k) {
    const double a = kTwoPi * k / views;
    const cv::Vec3d pos(centre.x + radius * std::cos(a), centre.y + radius * std::sin(a), height);
    const Eigen::Isometry3d pose = look_at(pos, {centre.x, centre.y, 1.0});
    map.integrate(render_points(course, pose, cam), pose, stamp);
    stamp += 0.1;
  }
  map.recenter({centre.x, centre.y, 0});
}

/// Occupied cells of the map whose centre lies within `d` metres (horizontally) of a course
/// obstacle footprint, and those farther.
struct OccupancyAudit {
  int near = 0, far = 0;
};
inline OccupancyAudit audit(const GlobalMap& map, const Course& course, double d) {
  OccupancyAudit a;
  const cv::Point o = map.window_origin();
  for (int r = 0; r < map.window_cells(); ++r)
    for (int c = 0; c < map.window_cells(); ++c) {
      const cv::Point cell(o.x + c, o.y + r);
      if (!map.occupied(cell)) continue;
      const cv::Vec2d p = map.cell_center(cell);
      (course.footprint_distance({p[0], p[1]}) <= d ? a.near : a.far)++;
    }
  return a;
}

}  // namespace uav::testkit
