// uav::GroundHeightFilter - the ground's height over a flight, from each frame's ground plane.
//
// Each frame that fits a ground plane gives one measurement of the ground's world height
// (p . up of the plane under the camera). Single frames are noisy (a RANSAC plane on a few
// hundred stereo points, a frame that sees more of an obstacle's base than of the floor), so
// the map uses the median of the last `window` measurements: one wrong frame in a window of
// 2k + 1 cannot move it, and a ground that really changes (a slope, a new floor) is followed
// within k frames. Nothing is assumed before the first measurement.
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

namespace uav {

/// Running median of the last measurements of the ground height (world frame, metres).
class GroundHeightFilter {
 public:
  /// `window` >= 1 measurements; throws Error{InvalidArgument} otherwise.
  explicit GroundHeightFilter(int window = 15);
  /// Adds one frame's measurement; throws Error{InvalidArgument} when not finite.
  void add(double world_height_m);
  /// Median of the kept measurements (the mean of the middle two for an even count); unset
  /// before the first.
  std::optional<double> value() const;
  /// Measurements added so far (all of them, not only those kept).
  std::size_t count() const { return count_; }

 private:
  std::vector<double> ring_;
  std::size_t window_, count_ = 0;
};

}  // namespace uav
