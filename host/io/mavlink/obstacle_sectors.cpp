// Sector layout, parameter checks and per-sector nearest-range selection of obstacle fans.
#include "mavlink/obstacle_sectors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "uav/error.hpp"

namespace uav::detail {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kMaxRangeM = 655.0;  // max + 1 cm must stay below UINT16_MAX

[[noreturn]] void bad(const char* op, const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, std::string(op) + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_params(const char* op, const ObstacleDistanceParams& p) {
  if (!(p.height_band_m > 0)) bad(op, "height_band_m = " + num(p.height_band_m) + " must be > 0");
  if (!(p.min_distance_m > 0))
    bad(op, "min_distance_m = " + num(p.min_distance_m) + " must be > 0");
  if (!(p.max_distance_m > p.min_distance_m))
    bad(op, "max_distance_m = " + num(p.max_distance_m) +
                " must be > min_distance_m = " + num(p.min_distance_m));
  if (!(p.max_distance_m <= kMaxRangeM))
    bad(op, "max_distance_m = " + num(p.max_distance_m) + " must be <= " + num(kMaxRangeM) +
                " (max + 1 cm must fit in uint16)");
  if (!(p.increment_deg >= 0))
    bad(op, "increment_deg = " + num(p.increment_deg) + " must be >= 0 (0 = automatic)");
  if (p.min_points < 1) bad(op, "min_points = " + num(p.min_points) + " must be >= 1");
  if (!std::isfinite(p.azimuth_offset_deg)) bad(op, "azimuth_offset_deg must be finite");
  const cv::Matx33d& r = p.camera_to_level;
  const cv::Matx33d should_be_eye = r.t() * r;
  double err = std::abs(cv::determinant(r) - 1.0);
  for (int i = 0; i < 9; ++i) err = std::max(err, std::abs(should_be_eye.val[i] - (i % 4 == 0)));
  if (!(err < 1e-6)) bad(op, "camera_to_level is not a rotation matrix (R^T R != I or det != 1)");
  if (p.ground) {
    const double n = cv::norm(p.ground->normal);
    if (!(n > 0) || !std::isfinite(n) || !std::isfinite(p.ground->d))
      bad(op, "ground.normal must be a finite non-zero vector and ground.d finite");
    if (!std::isfinite(p.ground_margin_m))
      bad(op, "ground.margin_m = " + num(p.ground_margin_m) + " must be finite");
  }
}

}  // namespace

FanLayout fan_layout(const char* op, double left_deg, double right_deg,
                     const ObstacleDistanceParams& p) {
  check_params(op, p);
  const double fov = right_deg - left_deg;
  if (!(fov > 0 && fov <= 360))
    bad(op, "horizontal field of view = " + num(fov) + " deg must be in (0, 360]");
  FanLayout f;
  f.first_edge_deg = left_deg;
  f.increment_deg =
      p.increment_deg > 0 ? p.increment_deg : std::max(fov / ObstacleDistance::kElements, 1.0);
  const double elements = std::ceil(fov / f.increment_deg - 1e-9);
  if (elements > ObstacleDistance::kElements)
    bad(op, "increment_deg = " + num(p.increment_deg) + ": 72 elements cover " +
                num(72 * p.increment_deg) + " deg, less than the field of view of " + num(fov) +
                " deg");
  f.in_view = static_cast<int>(elements);
  f.azimuth_offset_deg = p.azimuth_offset_deg;
  return f;
}

SectorAccumulator::SectorAccumulator(const FanLayout& fan, const ObstacleDistanceParams& p)
    : fan_(fan),
      band_(p.height_band_m),
      max_range_sq_(p.max_distance_m * p.max_distance_m),
      min_range_m_(p.min_distance_m),
      k_(p.min_points),
      min_cm_(static_cast<std::uint16_t>(std::lround(p.min_distance_m * 100))),
      max_cm_(static_cast<std::uint16_t>(std::lround(p.max_distance_m * 100))),
      nearest_(fan.in_view) {
  for (int i = 0; i < 9; ++i) r_[i] = p.camera_to_level.val[i];
  if (p.ground) {
    const GroundPlane& g = *p.ground;
    const double s = (g.d < 0 ? -1.0 : 1.0) / cv::norm(g.normal);
    for (int i = 0; i < 3; ++i) gn_[i] = s * g.normal[i];
    gd_ = s * g.d;
    margin_ = p.ground_margin_m;
    has_ground_ = true;
  }
  for (auto& h : nearest_) h.reserve(k_);
}

void SectorAccumulator::add_level_point(double x, double y, double z) {
  if (!(std::abs(y) <= band_)) return;
  const double range_sq = x * x + z * z;
  if (!(range_sq <= max_range_sq_)) return;
  const double sector = (std::atan2(x, z) * kRadToDeg - fan_.first_edge_deg) / fan_.increment_deg;
  if (!(sector >= 0 && sector < fan_.in_view)) return;
  std::vector<float>& heap = nearest_[static_cast<int>(sector)];
  const float range = static_cast<float>(std::sqrt(range_sq));
  if (static_cast<int>(heap.size()) < k_) {
    heap.push_back(range);
    std::push_heap(heap.begin(), heap.end());
  } else if (range < heap.front()) {
    std::pop_heap(heap.begin(), heap.end());
    heap.back() = range;
    std::push_heap(heap.begin(), heap.end());
  }
}

ObstacleDistance SectorAccumulator::finish() const {
  ObstacleDistance od;
  od.increment_deg = static_cast<float>(fan_.increment_deg);
  // The centre of element 0 relative to the vehicle's front, wrapped into (-180, 180].
  double offset =
      std::fmod(fan_.first_edge_deg + fan_.increment_deg / 2 + fan_.azimuth_offset_deg, 360.0);
  if (offset > 180) offset -= 360;
  if (offset <= -180) offset += 360;
  od.angle_offset_deg = static_cast<float>(offset);
  od.min_distance_cm = min_cm_;
  od.max_distance_cm = max_cm_;
  od.elements_in_view = fan_.in_view;
  for (int i = 0; i < fan_.in_view; ++i) {
    const std::vector<float>& heap = nearest_[i];
    if (static_cast<int>(heap.size()) < k_) {
      od.distances_cm[i] = static_cast<std::uint16_t>(max_cm_ + 1);
    } else {
      const double range = std::max(static_cast<double>(heap.front()), min_range_m_);
      const long cm = std::lround(range * 100);
      od.distances_cm[i] = static_cast<std::uint16_t>(std::clamp<long>(cm, min_cm_, max_cm_));
    }
  }
  return od;
}

}  // namespace uav::detail
