// Obstacle courses for map/planner tests and benchmarks: analytic geometry, a depth renderer
// (pinhole camera, camera-frame points as the stereo pipeline gives them) and reference paths.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

namespace uav::testkit {

/// Vertical cylinder standing on the ground (world z up, ground z = 0).
struct Cylinder {
  cv::Point2d centre;
  double radius = 0.5;
  double height = 2.5;
};

/// Axis-aligned box [min.x, max.x] x [min.y, max.y] x [z_min, z_max].
struct Box {
  cv::Point2d min, max;
  double z_min = 0, z_max = 2.5;
};

/// A course: obstacles on a ground plane z = 0.
struct Course {
  std::vector<Cylinder> cylinders;
  std::vector<Box> boxes;
  /// Horizontal distance from p to the nearest obstacle footprint (0 inside one).
  double footprint_distance(cv::Point2d p) const;
  /// Smallest footprint_distance over the polyline (x, y of the points), sampled every `step` m
  /// plus every vertex.
  double polyline_distance(const std::vector<cv::Vec3d>& pts, double step = 0.01) const;
};

/// Pinhole camera of the renderer.
struct RenderCamera {
  int width = 320, height = 240;
  double fx = 200, fy = 200, cx = 159.5, cy = 119.5;
  int step = 2;             ///< every step-th pixel in x and y (the stereo pipeline uses 2)
  double max_range_m = 25;  ///< no point beyond
  cv::Matx33d k() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
};

/// Camera (x right, y down, z forward) at `position` looking along yaw (radians from +x,
/// counter-clockwise) and pitched down by `pitch` radians; returns camera_to_world.
Eigen::Isometry3d look_pose(const cv::Vec3d& position, double yaw, double pitch = 0);
/// Camera at `position` looking at `target`.
Eigen::Isometry3d look_at(const cv::Vec3d& position, const cv::Vec3d& target);

/// Ray-casts the course (and the ground) for every step-th pixel; camera-frame points of the
/// nearest hit within max_range_m.
std::vector<cv::Vec3f> render_points(const Course& course, const Eigen::Isometry3d& camera_to_world,
                                     const RenderCamera& cam = {});

/// Length of the shortest path from a to b keeping horizontal distance >= `clearance` from
/// every cylinder (only cylinders): visibility graph over `samples` points on each inflated
/// circle, exact up to the polygon (inscribed chords, so never longer than the optimum by more
/// than the sagitta effect, ~1e-4 relative for 120 samples). Negative when none.
double shortest_path_around_cylinders(const Course& course, cv::Point2d a, cv::Point2d b,
                                      double clearance, int samples = 120);

/// Length of the shortest path from a to b keeping horizontal distance >= `clearance` from
/// every cylinder and box: visibility graph over `samples` points on each inflated circle and
/// samples / 4 + 1 on each inflated box corner arc (circumscribed, so chords stay clear).
/// Negative when none.
double shortest_path_with_clearance(const Course& course, cv::Point2d a, cv::Point2d b,
                                    double clearance, int samples = 120);

/// Length of the shortest path from a to b around one convex polygon (CCW or CW), a and b
/// outside it: the shorter way round the convex hull of the polygon and the two points.
double shortest_path_around_convex(const std::vector<cv::Point2d>& polygon, cv::Point2d a,
                                   cv::Point2d b);

/// Boundary of a box's footprint inflated by r (rounded corners), `per_corner` points per
/// quarter circle.
std::vector<cv::Point2d> inflated_box(const Box& b, double r, int per_corner = 64);

}  // namespace uav::testkit
