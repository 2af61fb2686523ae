// uav::next_waypoint - the planned path checked against the current frame's free image regions.
//
// The map and planner see the world as it was fused over many frames; the stereo result of the
// current frame says which directions are free *now* (the Guidance paper's "feasible region
// judged safe in 3-D"). next_waypoint takes the point of the path `lookahead_m` ahead of the
// vehicle (the carrot), projects it into the camera, and keeps it when it falls inside a free
// region that is free at least up to the carrot's depth (or up to the farthest distance any
// region covers, when the carrot is beyond it). Otherwise it aims at the centre of the free
// region whose direction is closest (smallest angle) to the carrot's, at the depth
// min(region distance, carrot depth): a point the current frame judged free.
//
// Frames: path and result in the world frame; `camera_to_world` maps the camera frame (x right,
// y down, z forward) into it; `camera_matrix` and the regions' pixels belong to the same image
// (for the stereo pipeline: the rectified left image). Depth = camera z, metres.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

namespace uav {

/// A part of the current image judged free in 3-D up to `distance_m` (e.g. one distance band's
/// feasible region: the band's distance, the region's box and its most clear pixel).
struct FreeImageRegion {
  cv::Rect2d bbox_px;     ///< pixels of the region's bounding box
  cv::Point2d center_px;  ///< pixel to aim at when steering into the region
  double distance_m = 0;  ///< free at least up to this depth, metres (> 0)
};

/// How next_waypoint chose.
enum class WaypointStatus {
  InFreeRegion,  ///< the carrot lies in a free region: fly to it
  Redirected,    ///< the carrot is not in a free region: fly to the closest free direction
  OutOfView,     ///< the carrot is behind the camera: no check possible (turn first)
  NoFreeRegion   ///< no region is free: hold position (the waypoint is the camera centre)
};

/// "in_free_region", "redirected", "out_of_view", "no_free_region".
const char* to_string(WaypointStatus status) noexcept;

/// Tuning of next_waypoint.
struct NextWaypointParams {
  double lookahead_m = 2.0;  ///< arc length from the vehicle's nearest path point (> 0)
};

/// The choice for this frame.
struct NextWaypoint {
  WaypointStatus status = WaypointStatus::NoFreeRegion;
  cv::Vec3d waypoint_world;  ///< where to fly next
  cv::Vec3d carrot_world;    ///< the path point lookahead_m ahead
  int region = -1;           ///< index of the region used (-1: none)
  double turn_deg = 0;       ///< angle between the carrot's and the waypoint's directions
};

/// Chooses the next waypoint (see the file comment). Throws Error{InvalidArgument} for an
/// empty path, non-finite pose, a camera matrix without positive focal lengths, or a region
/// with distance_m <= 0.
NextWaypoint next_waypoint(const std::vector<cv::Vec3d>& path_world,
                           const Eigen::Isometry3d& camera_to_world,
                           const cv::Matx33d& camera_matrix,
                           const std::vector<FreeImageRegion>& regions,
                           const NextWaypointParams& params = {});

}  // namespace uav
