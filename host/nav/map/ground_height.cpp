// GroundHeightFilter: a ring of the last measurements and their median.
#include "uav/ground_height.hpp"

#include <algorithm>
#include <cmath>

#include "uav/error.hpp"

namespace uav {

GroundHeightFilter::GroundHeightFilter(int window) {
  if (window < 1)
    throw Error(ErrorCode::InvalidArgument, "GroundHeightFilter: window must be >= 1");
  window_ = static_cast<std::size_t>(window);
  ring_.reserve(window_);
}

void GroundHeightFilter::add(double world_height_m) {
  if (!std::isfinite(world_height_m))
    throw Error(ErrorCode::InvalidArgument, "GroundHeightFilter::add: height must be finite");
  if (ring_.size() < window_)
    ring_.push_back(world_height_m);
  else
    ring_[count_ % window_] = world_height_m;
  ++count_;
}

std::optional<double> GroundHeightFilter::value() const {
  if (ring_.empty()) return std::nullopt;
  std::vector<double> v = ring_;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

}  // namespace uav
