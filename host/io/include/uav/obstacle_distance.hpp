// Horizontal obstacle fan (the content of MAVLink OBSTACLE_DISTANCE) from depth or 3-D points.
#pragma once
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "uav/ground_plane.hpp"

namespace uav {

/// How an obstacle fan is built.
struct ObstacleDistanceParams {
  double height_band_m = 1.0;    ///< keep points with |y_level| <= band (camera at y = 0)
  double max_distance_m = 10.0;  ///< farther points are ignored; clear sectors read max + 1 cm
  double min_distance_m = 0.2;   ///< nearer points are clamped to this range
  /// Angular width of one element, degrees. 0 = automatic: horizontal field of view / 72 or
  /// 1 degree, whichever is coarser. 72 elements must cover the field of view.
  double increment_deg = 0;
  /// Rotation from the camera frame (x right, y down, z forward) into a level frame with the
  /// same axis convention: X_level = R X_camera, with the vehicle's roll and pitch (and the
  /// camera's mounting tilt) removed, z_level the camera's heading (its optical axis projected
  /// on the horizontal plane). Azimuths are measured in this frame, so the fan's layout
  /// follows the camera's view.
  cv::Matx33d camera_to_level = cv::Matx33d::eye();
  /// Heading of z_level relative to the vehicle's front, degrees, positive clockwise seen from
  /// above (a camera mounted yawed 30 deg right: +30). Added to the fan's angle_offset, so that
  /// the message's azimuths are relative to the vehicle's front as MAV_FRAME_BODY_FRD wants.
  double azimuth_offset_deg = 0;
  /// When set, ground points (height above this plane below ground_margin_m) are dropped.
  /// `normal` need not be unit length here; the camera's side of the plane counts as up:
  /// h = s (n . X + d) / |n| with s = sign(d) (s = 1 when d = 0).
  std::optional<GroundPlane> ground;
  double ground_margin_m = 0.15;  ///< points lower than this above the ground are dropped
  /// Robustness to single-pixel outliers: a sector's value is the range of its
  /// min_points-th nearest point (1 = the plain minimum). A sector with fewer points in the
  /// band and range reads "clear". Default 5.
  int min_points = 5;
  /// The pixel columns [start, end) of the depth map that the sensor can measure
  /// (obstacle_distance_from_depth only): the fan spans just their horizontal view and the
  /// other columns are ignored, so that a stereo rig's blind strip (left of SAD's valid
  /// region the right camera cannot show the searched disparities) reads "unknown" instead
  /// of "clear". cv::Range::all() = every column.
  cv::Range view_columns = cv::Range::all();
};

/// A horizontal fan of distances, laid out as MAVLink OBSTACLE_DISTANCE (common.xml, id 330).
///
/// Element i covers the azimuth interval centred on angle_offset_deg + i * increment_deg
/// (0 = the vehicle's front, positive clockwise seen from above, i.e. towards +x / right, the
/// MAV_FRAME_BODY_FRD yaw sense; angle_offset_deg in (-180, 180]), width increment_deg.
/// Values, centimetres:
///   * UINT16_MAX (kUnknown): the element is outside the camera's view;
///   * max_distance_cm + 1: inside the view, nothing closer than max_distance_cm;
///   * else the horizontal (level-plane) range to the obstacle, in [min_distance_cm,
///     max_distance_cm].
struct ObstacleDistance {
  static constexpr int kElements = 72;               ///< MAVLink's fixed array length
  static constexpr std::uint16_t kUnknown = 0xFFFF;  ///< UINT16_MAX: not seen / unused
  static constexpr std::uint8_t kFrameBodyFrd = 12;  ///< MAV_FRAME_BODY_FRD
  static constexpr std::uint8_t kSensorUnknown = 4;  ///< MAV_DISTANCE_SENSOR_UNKNOWN

  std::array<std::uint16_t, kElements> distances_cm = unknown_fan();  ///< see above
  float increment_deg = 0;     ///< element width, degrees (MAVLink increment_f)
  float angle_offset_deg = 0;  ///< centre of element 0, degrees (MAVLink angle_offset)
  std::uint16_t min_distance_cm = 0;
  std::uint16_t max_distance_cm = 0;
  std::uint8_t frame = kFrameBodyFrd;         ///< MAV_FRAME of the yaw angles
  std::uint8_t sensor_type = kSensorUnknown;  ///< MAV_DISTANCE_SENSOR (stereo: "unknown")
  std::uint64_t time_usec = 0;                ///< timestamp, microseconds; the caller stamps it
  int elements_in_view = 0;  ///< elements 0 .. elements_in_view-1 are inside the view

  /// All 72 elements UINT16_MAX.
  static constexpr std::array<std::uint16_t, kElements> unknown_fan() {
    std::array<std::uint16_t, kElements> a{};
    for (auto& v : a) v = kUnknown;
    return a;
  }
};

/// Obstacle fan from a depth map.
///
/// `depth` is CV_32FC1, metres along the optical axis z, 0 (or non-finite, or negative) =
/// invalid. Pixel (u, v) with depth z is the camera-frame point
///   X = ((u - cx) / fx * z, (v - cy) / fy * z, z)
/// (pinhole, pixel centres at integer coordinates, fx, fy, cx, cy in pixels). Each point is
/// dropped when it is ground (p.ground), then moved to the level frame X_l = R X; it is kept
/// when |y_l| <= height_band_m and its horizontal range r = sqrt(x_l^2 + z_l^2) is at most
/// max_distance_m; its azimuth is atan2(x_l, z_l).
///
/// The fan spans the horizontal view of the measured columns [c0, c1) (p.view_columns; all
/// columns by default: c0 = 0, c1 = W), from the left edge of pixel column c0,
/// atan((c0 - 0.5 - cx) / fx), to the right edge of column c1-1, atan((c1 - 0.5 - cx) / fx):
/// the field of view fov is their difference and angle_offset = left edge + increment / 2
/// (= -fov/2 + increment/2 when cx is centred) + p.azimuth_offset_deg, wrapped into
/// (-180, 180]. Elements that overlap the view are "in view"
/// (never UINT16_MAX; max + 1 where nothing is seen, even where depth is invalid); the others
/// are UINT16_MAX. Points outside the in-view elements are ignored.
///
/// Value of an in-view element: the range of its p.min_points-th nearest kept point (outlier
/// rejection: up to min_points - 1 isolated pixels are ignored), clamped below to
/// min_distance_m, rounded to cm; max + 1 when it has fewer kept points.
/// Throws Error{InvalidArgument} naming the argument: depth empty or not CV_32FC1, fx or fy
/// not > 0, view_columns empty or outside the image, and the parameter checks of
/// obstacle_distance_from_points.
ObstacleDistance obstacle_distance_from_depth(const cv::Mat& depth, double fx, double fy, double cx,
                                              double cy, const ObstacleDistanceParams& p);

/// Obstacle fan from 3-D points in the camera frame (metres), e.g. a stereo point cloud.
///
/// Same selection and values as obstacle_distance_from_depth; the fan is centred straight
/// ahead: angle_offset = -horizontal_fov_deg / 2 + increment / 2, and the first
/// ceil(fov / increment) elements (at most 72) are in view. Non-finite points are ignored.
/// Throws Error{InvalidArgument} naming the argument when horizontal_fov_deg is not in
/// (0, 360], height_band_m <= 0, min_distance_m <= 0 or >= max_distance_m, max_distance_m
/// above 655 m (max + 1 cm must fit below UINT16_MAX), increment_deg < 0 or 72 elements of
/// it do not cover the field of view, min_points < 1, camera_to_level is not a rotation, or
/// azimuth_offset_deg is not finite.
ObstacleDistance obstacle_distance_from_points(const std::vector<cv::Point3f>& points_camera,
                                               double horizontal_fov_deg,
                                               const ObstacleDistanceParams& p);

}  // namespace uav
