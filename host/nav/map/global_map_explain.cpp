// GlobalMap's watched cell: the account of what each frame did to it (watch_cell, describe).
#include <algorithm>
#include <cstdio>
#include <string>

#include "uav/global_map.hpp"

namespace uav {

void GlobalMap::watch_cell(cv::Point cell) {
  watching_ = true;
  watched_ = cell;
  account_ = CellAccount{};
  account_.cell = cell;
}

void GlobalMap::note_point(bool beyond_range, bool is_point, double z, double height,
                           double trust) {
  WatchedPoint w;
  w.z = z;
  w.sigma_z = depth_sigma(z);
  w.height = height;
  w.trust = trust;
  const bool band = height >= params_.flight_band_min_m && height <= params_.flight_band_max_m;
  w.fate = beyond_range                          ? PointFate::BeyondRange
           : z > max_sigma_depth_                ? PointFate::BeyondSigma
           : height < params_.min_point_height_m ? PointFate::BelowGround
           : !is_point                           ? PointFate::OutOfWindow
           : band                                ? PointFate::Band
                                                 : PointFate::OffBand;
  account_.points.push_back(w);
}

std::string GlobalMap::refusals(const Bucket& bk) const {
  std::string out;
  auto add = [&](const char* word) { out += out.empty() ? word : std::string(" ") + word; };
  if (bk.trust_sixths < 6 * params_.min_hit_points) add("weight");
  if (bk.tail) add("tail");
  if (params_.max_pass_ratio > 0 && 6.0 * bk.passes > params_.max_pass_ratio * bk.band_sixths)
    add("pass");
  if (bk.band_area < min_area_sixths_) add("area");
  if (bk.measured_sixths < params_.min_measured_share * bk.band_sixths) add("measured");
  return out;
}

void GlobalMap::note_verdict(std::size_t sl) {
  CellAccount& a = account_;
  a.log_odds_before = log_odds_[sl];
  a.crossed_bins = cleared_[sl];
  a.supported_bins = supported_bins(sl, band_bins_);
  const std::int32_t bi = bucket_of_[sl];
  if (bi >= 0) {
    const Bucket& bk = buckets_[bi];
    a.band_weight = bk.band_sixths / 6.0;
    a.trusted_weight = bk.trust_sixths / 6.0;
    a.measured_weight = bk.measured_sixths / 6.0;
    a.densest_neighbour = densest_neighbour(bk) / 6.0;
    a.tail = bk.tail;
    a.passes = bk.passes;
    a.band_area_m2 = bk.band_area / 6.0;
    a.hit = is_hit(bk);
    if (bk.band_sixths > 0) a.refused = refusals(bk);
  }
  // apply_evidence's rule for a crossed cell that is no hit.
  if (!a.hit && a.crossed_bins != 0) {
    a.miss_kept = (a.supported_bins != 0 && (a.crossed_bins & a.supported_bins) == 0) ||
                  (bi >= 0 && holds(buckets_[bi]));
    a.miss = !a.miss_kept;
  }
  const double step = a.hit ? params_.log_odds_hit : a.miss ? params_.log_odds_miss : 0.0;
  const double next = a.log_odds_before + step;
  a.clamped = next > params_.clamp_max || next < params_.clamp_min;
}

namespace {

const char* fate_name(GlobalMap::PointFate f) {
  switch (f) {
    case GlobalMap::PointFate::Band:
      return "band";
    case GlobalMap::PointFate::OffBand:
      return "off-band";
    case GlobalMap::PointFate::BelowGround:
      return "ground";
    case GlobalMap::PointFate::BeyondSigma:
      return "beyond-z_max";
    case GlobalMap::PointFate::BeyondRange:
      return "beyond-range";
    case GlobalMap::PointFate::OutOfWindow:
      return "window";
  }
  return "?";
}

}  // namespace

std::string GlobalMap::describe(const CellAccount& a, int max_points) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "cell (%d, %d): L %.2f -> %.2f%s", a.cell.x, a.cell.y,
                a.log_odds_before, a.log_odds_after, a.clamped ? " (clamped)" : "");
  out += line;
  out += a.hit ? ", hit" : a.miss ? ", miss" : a.miss_kept ? ", crossed off its support" : "";
  if (!a.refused.empty()) out += ", refused by: " + a.refused;
  out += "\n";
  std::snprintf(line, sizeof line,
                "  weight %.2f, trusted %.2f, measured %.2f, densest neighbour %.2f%s, passes %d, "
                "area %.4f m2, rays' bins %#x, support %#x\n",
                a.band_weight, a.trusted_weight, a.measured_weight, a.densest_neighbour,
                a.tail ? " (tail)" : "", a.passes, a.band_area_m2, a.crossed_bins,
                a.supported_bins);
  out += line;
  int listed = 0, rest = 0;
  double rest_lo = 0, rest_hi = 0;
  for (const WatchedPoint& p : a.points) {
    if (listed < max_points) {
      std::snprintf(line, sizeof line, "  point z %.2f sigma %.3f trust %.2f h %.2f: %s\n", p.z,
                    p.sigma_z, p.trust, p.height, fate_name(p.fate));
      out += line;
      ++listed;
      continue;
    }
    rest_lo = rest == 0 ? p.z : std::min(rest_lo, p.z);
    rest_hi = rest == 0 ? p.z : std::max(rest_hi, p.z);
    ++rest;
  }
  if (rest > 0) {
    std::snprintf(line, sizeof line, "  ... %d more points, z %.2f .. %.2f\n", rest, rest_lo,
                  rest_hi);
    out += line;
  }
  for (const WatchedNode& n : a.nodes) {
    std::snprintf(line, sizeof line,
                  "  node of (%d, %d): %d points at z %.2f, scale %.3f, trusted %.2f\n", n.from.x,
                  n.from.y, n.points, n.z, n.scale, n.trust_sixths / 6.0);
    out += line;
  }
  return out;
}

}  // namespace uav
