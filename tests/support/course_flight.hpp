// Closed-loop flights through rendered gap courses (synth CourseLayout::GapRow): render the
// stereo pair at the vehicle's pose (optionally through a JPEG round trip), detect, fuse into a
// GlobalMap with the stereo sensor model and the filtered ground, plan to the course's goal and
// fly a step along the plan; then score the flown track against the true obstacles.
#pragma once
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "support/synthetic_course.hpp"
#include "uav/global_map.hpp"
#include "uav/runtime.hpp"
#include "uav/synth.hpp"

namespace uav::testkit {

struct CourseFlightOptions {
  cv::Size size{320, 240};
  double focal = 225;    ///< pixels (baseline 0.12 m)
  int jpeg_quality = 0;  ///< 1..100: frames pass through JPEG of this quality; 0: none
  double step_m = 0.3;   ///< flown per frame along the plan
  int max_frames = 45;   ///< gives up after this many frames
  double low_texture_fraction = 0.4;
  double clearance_m = 0.35;  ///< the scoring clearance from the true obstacles
  /// Changes the map's parameters (stereo_map_params') before the map is made; empty: none.
  std::function<void(GlobalMapParams&)> tune_map;
  /// Called each frame with the map, the frame index and the vehicle's position: before the
  /// frame's integrate (after = false; e.g. to watch a cell) and after its plan (after = true).
  std::function<void(GlobalMap&, int frame, const cv::Vec3d& position, bool after)> inspect_map;
};

/// What one flight did and how it scores.
struct CourseFlight {
  unsigned seed = 0;
  bool arrived = false;     ///< reached the goal, or the tolerance point the planner named
  bool goal_exact = true;   ///< the last plan ended at the goal itself
  std::string last_reason;  ///< of the last plan ("" when it reached the goal exactly)
  int frames = 0;
  std::vector<cv::Vec3d> track;  ///< plane points (x, z of the synth world, 0): start first
  double length_m = 0;
  cv::Point2d goal;  ///< the course's goal in the plane (x, z)
  /// Shortest start -> goal path keeping clearance_m from the true obstacles (analytic; to the
  /// nearest point with that clearance when the goal lacks it): a property of the course, the
  /// same bar for every image size and codec, whatever the flight did.
  double shortest_m = 0;
  double clearance_m = 0;  ///< least distance of the track to a true obstacle
  Course truth;            ///< the course's obstacles in the plane (x, z)
  int occupied_cells = 0;  ///< of the map at the end
  /// Of those, the cells whose centre lies >= 0.6 m from every true footprint and the back
  /// wall (phantoms), and the least distance of the flown track to one (inf when none).
  int phantom_cells = 0;
  double phantom_track_m = 0;
  /// Least distance from the vehicle to a phantom of the map, over every frame's plan.
  double phantom_near_m = 0;
  /// Arrived, track clearance >= clearance_m and length <= 1.15 x shortest_m.
  bool passed(double min_clearance) const {
    return arrived && clearance_m >= min_clearance && shortest_m > 0 &&
           length_m <= 1.15 * shortest_m;
  }
};

/// The true obstacles of a synth scene as a Course in the horizontal plane (x, z): boxes
/// (yaw 0) and poles; frames are not supported (throws std::invalid_argument).
Course plane_course(const synth::SynthScene& scene);

/// One occupied cell of a map: its global index and its centre in the plane (synth x, z).
struct OccupiedCell {
  cv::Point cell;
  cv::Point2d centre;
};
/// The map's occupied cells (synth world: up is -y), in window order.
std::vector<OccupiedCell> occupied_cells(const GlobalMap& map);
/// Flies gap course `seed` closed loop (see the file comment).
CourseFlight fly_gap_course(Runtime& rt, unsigned seed, const CourseFlightOptions& options = {});

}  // namespace uav::testkit
