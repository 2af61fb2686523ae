// GlobalMap: construction, frames, the rolling window and per-cell queries.
#include "uav/global_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav/error.hpp"

namespace uav {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, "GlobalMap: " + what);
}

void validate(const GlobalMapParams& p) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(p.cell_m > 0) || !finite(p.cell_m)) bad("cell_m must be > 0");
  if (!(p.window_m >= 2 * p.cell_m) || !finite(p.window_m))
    bad("window_m must be at least two cells");
  if (std::lround(p.window_m / p.cell_m) > 8192) bad("window_m / cell_m must be <= 8192");
  if (!finite(cv::norm(p.up)) || cv::norm(p.up) < 1e-9) bad("up must be a non-zero vector");
  if (!finite(p.ground_height_m)) bad("ground_height_m must be finite");
  if (p.hist_bins < 1 || p.hist_bins > 32) bad("hist_bins must be in 1..32");
  if (!(p.hist_max_m > p.hist_min_m) || !finite(p.hist_min_m) || !finite(p.hist_max_m))
    bad("hist_max_m must be > hist_min_m");
  if (!(p.flight_band_max_m > p.flight_band_min_m) || !finite(p.flight_band_min_m) ||
      !finite(p.flight_band_max_m))
    bad("flight_band_max_m must be > flight_band_min_m");
  if (!(p.log_odds_hit > 0) || !finite(p.log_odds_hit)) bad("log_odds_hit must be > 0");
  if (!(p.log_odds_miss < 0) || !finite(p.log_odds_miss)) bad("log_odds_miss must be < 0");
  if (!(p.clamp_min < 0 && p.clamp_max > 0) || !finite(p.clamp_min) || !finite(p.clamp_max))
    bad("clamp_min must be < 0 < clamp_max");
  if (!(p.occupied_threshold >= p.clamp_min && p.occupied_threshold < p.clamp_max))
    bad("occupied_threshold must be in [clamp_min, clamp_max)");
  if (!(p.max_range_m > 0) || !finite(p.max_range_m)) bad("max_range_m must be > 0");
  if (!(p.min_point_height_m < p.flight_band_min_m) || !finite(p.min_point_height_m))
    bad("min_point_height_m must be < flight_band_min_m");
  if (p.min_hit_points < 1) bad("min_hit_points must be >= 1");
  if (!(p.point_spacing_rad >= 0 && p.point_spacing_rad < 1))
    bad("point_spacing_rad must be in [0, 1)");
  if (!(p.min_hit_area_m2 >= 0) || !finite(p.min_hit_area_m2)) bad("min_hit_area_m2 must be >= 0");
  if (!(p.min_measured_share >= 0 && p.min_measured_share <= 1))
    bad("min_measured_share must be in [0, 1]");
  if (!(p.min_neighbour_share >= 0 && p.min_neighbour_share < 1))
    bad("min_neighbour_share must be in [0, 1)");
  if (!(p.max_pass_ratio >= 0) || !finite(p.max_pass_ratio)) bad("max_pass_ratio must be >= 0");
  if (!(p.trust_taper >= 0 && p.trust_taper <= 1)) bad("trust_taper must be in [0, 1]");
  if (p.tail_holds < 0 || p.tail_holds > 2) bad("tail_holds must be 0, 1 or 2");
  if (!(p.tail_memory >= 0 && p.tail_memory < 1)) bad("tail_memory must be in [0, 1)");
  if (!(p.tail_hysteresis > 0 && p.tail_hysteresis <= 1)) bad("tail_hysteresis must be in (0, 1]");
  if (p.min_support_points < 1) bad("min_support_points must be >= 1");
  if (!(p.support_fraction >= 0 && p.support_fraction <= 1))
    bad("support_fraction must be in [0, 1]");
  if (!(p.min_crossing_cells >= 0 && p.min_crossing_cells < 1))
    bad("min_crossing_cells must be in [0, 1)");
  if (!(p.disparity_sigma_px >= 0) || !finite(p.disparity_sigma_px))
    bad("disparity_sigma_px must be >= 0");
  if (p.disparity_sigma_px > 0 && (!(p.focal_baseline_px_m > 0) || !finite(p.focal_baseline_px_m)))
    bad("focal_baseline_px_m must be > 0 with a disparity_sigma_px");
  if (!std::isnan(p.max_sigma_m) && (!(p.max_sigma_m > 0) || !finite(p.max_sigma_m)))
    bad("max_sigma_m must be > 0 (or NaN: half a cell)");
}

int floor_div(int a, int n) {
  return a >= 0 ? a / n : -((-a + n - 1) / n);
}
int mod(int a, int n) {
  return a - floor_div(a, n) * n;
}

}  // namespace

GlobalMapParams stereo_map_params(double disparity_sigma_px, double focal_baseline_px_m,
                                  double point_spacing_rad) {
  GlobalMapParams p;
  p.disparity_sigma_px = disparity_sigma_px;
  p.focal_baseline_px_m = focal_baseline_px_m;
  p.min_hit_points = 3;
  p.min_neighbour_share = 0.2;
  p.max_pass_ratio = 6;
  p.trust_taper = 0.3;
  p.point_spacing_rad = point_spacing_rad;
  return p;
}

GlobalMap::GlobalMap(const GlobalMapParams& params) : params_(params) {
  validate(params_);
  up_ = params_.up / cv::norm(params_.up);
  const cv::Vec3d x(1, 0, 0), y(0, 1, 0);
  cv::Vec3d e1 = x - up_ * up_.dot(x);
  if (cv::norm(e1) < 1e-6) e1 = y - up_ * up_.dot(y);
  e1_ = e1 / cv::norm(e1);
  e2_ = up_.cross(e1_);
  n_ = std::max(2, static_cast<int>(std::lround(params_.window_m / params_.cell_m)));
  bin_m_ = (params_.hist_max_m - params_.hist_min_m) / params_.hist_bins;
  bins_ = {params_.hist_min_m, 1.0 / bin_m_, static_cast<double>(params_.hist_bins - 1)};
  max_sigma_m_ = std::isnan(params_.max_sigma_m) ? 0.5 * params_.cell_m : params_.max_sigma_m;
  if (params_.disparity_sigma_px > 0) set_disparity_sigma(params_.disparity_sigma_px);
  if (params_.point_spacing_rad > 0) {
    area_per_z2_ = params_.point_spacing_rad * params_.point_spacing_rad;
    min_area_sixths_ = 6 * params_.min_hit_area_m2;
  }
  for (int b = 0; b < params_.hist_bins; ++b) {
    const double lo = bin_bottom(b), hi = bin_bottom(b + 1);
    if (hi > params_.flight_band_min_m && lo < params_.flight_band_max_m) band_bins_ |= 1u << b;
  }
  const std::size_t cells = static_cast<std::size_t>(n_) * n_;
  hist_.assign(cells * params_.hist_bins, 0);
  log_odds_.assign(cells, 0.f);
  stamp_.assign(cells, kNaN);
  share_.assign(params_.tail_memory > 0 ? cells : 0, std::numeric_limits<float>::quiet_NaN());
  bucket_of_.assign(cells, -1);
  cleared_.assign(cells, 0);
  buckets_.reserve(cells);
  cleared_list_.assign(cells, 0);
  i0_ = -n_ / 2;
  j0_ = -n_ / 2;
  ring_c_ = mod(i0_, n_);
  ring_r_ = mod(j0_, n_);
}

cv::Vec2d GlobalMap::to_plane(const cv::Vec3d& w) const {
  return {w.dot(e1_), w.dot(e2_)};
}

double GlobalMap::height_above_ground(const cv::Vec3d& w) const {
  return w.dot(up_) - params_.ground_height_m;
}

cv::Vec3d GlobalMap::to_world(const cv::Vec2d& plane, double h) const {
  return e1_ * plane[0] + e2_ * plane[1] + up_ * (h + params_.ground_height_m);
}

cv::Point GlobalMap::cell_of(const cv::Vec2d& plane) const {
  return {static_cast<int>(std::floor(plane[0] / params_.cell_m)),
          static_cast<int>(std::floor(plane[1] / params_.cell_m))};
}

cv::Vec2d GlobalMap::cell_center(cv::Point c) const {
  return {(c.x + 0.5) * params_.cell_m, (c.y + 0.5) * params_.cell_m};
}

bool GlobalMap::in_window(cv::Point c) const {
  return c.x >= i0_ && c.x < i0_ + n_ && c.y >= j0_ && c.y < j0_ + n_;
}

std::size_t GlobalMap::slot(cv::Point c) const {
  return static_cast<std::size_t>(mod(c.y, n_)) * n_ + mod(c.x, n_);
}

void GlobalMap::clear_slot(std::size_t s) {
  std::fill_n(hist_.begin() + s * params_.hist_bins, params_.hist_bins, 0);
  log_odds_[s] = 0.f;
  stamp_[s] = kNaN;
  if (!share_.empty()) share_[s] = std::numeric_limits<float>::quiet_NaN();
}

void GlobalMap::clear() {
  std::fill(hist_.begin(), hist_.end(), 0);
  std::fill(log_odds_.begin(), log_odds_.end(), 0.f);
  std::fill(stamp_.begin(), stamp_.end(), kNaN);
  std::fill(share_.begin(), share_.end(), std::numeric_limits<float>::quiet_NaN());
}

void GlobalMap::clear_footprint(const cv::Vec3d& vehicle_world, double radius_m, double stamp_s) {
  const cv::Vec2d p = to_plane(vehicle_world);
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(stamp_s))
    throw Error(ErrorCode::InvalidArgument,
                "GlobalMap::clear_footprint: vehicle point and stamp must be finite");
  if (!(radius_m >= 0) || !std::isfinite(radius_m))
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::clear_footprint: radius_m must be >= 0");
  const cv::Point own = cell_of(p);
  const int reach = static_cast<int>(std::ceil(radius_m / params_.cell_m)) + 1;
  for (int dj = -reach; dj <= reach; ++dj)
    for (int di = -reach; di <= reach; ++di) {
      const cv::Point c(own.x + di, own.y + dj);
      if (!in_window(c)) continue;
      const cv::Vec2d m = cell_center(c);
      if ((di != 0 || dj != 0) && std::hypot(m[0] - p[0], m[1] - p[1]) > radius_m) continue;
      const std::size_t s = slot(c);
      log_odds_[s] = static_cast<float>(params_.clamp_min);
      std::uint16_t* h = &hist_[s * params_.hist_bins];
      for (int b = 0; b < params_.hist_bins; ++b)
        if (band_bins_ >> b & 1u) h[b] = 0;
      stamp_[s] = stamp_s;
    }
}

void GlobalMap::set_ground_height(double world_height_m) {
  if (!std::isfinite(world_height_m))
    throw Error(ErrorCode::InvalidArgument,
                "GlobalMap::set_ground_height: world_height_m must be finite");
  params_.ground_height_m = world_height_m;
}

void GlobalMap::set_disparity_sigma(double px) {
  if (!(params_.disparity_sigma_px > 0))
    throw Error(ErrorCode::InvalidArgument,
                "GlobalMap::set_disparity_sigma: the map was made without the sensor model");
  if (!(px > 0) || !std::isfinite(px))
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::set_disparity_sigma: px must be > 0");
  params_.disparity_sigma_px = px;
  sigma_per_z2_ = px / params_.focal_baseline_px_m;
  max_sigma_depth_ = std::sqrt(max_sigma_m_ / sigma_per_z2_);
}

void GlobalMap::recenter(const cv::Vec3d& world) {
  const cv::Vec2d p = to_plane(world);
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::recenter: world point must be finite");
  recenter_plane(p[0], p[1]);
}

void GlobalMap::recenter_plane(double a, double b) {
  const cv::Point c = cell_of({a, b});
  const int ni0 = c.x - n_ / 2, nj0 = c.y - n_ / 2;
  const int di = ni0 - i0_, dj = nj0 - j0_;
  if (di == 0 && dj == 0) return;
  if (std::abs(di) >= n_ || std::abs(dj) >= n_) {
    clear();
  } else {
    // Columns (global i) that leave the window reuse their ring slots for the new ones.
    const int ci_lo = di > 0 ? i0_ : ni0 + n_, ci_hi = di > 0 ? ni0 : i0_ + n_;
    for (int i = ci_lo; i < ci_hi; ++i)
      for (int r = 0; r < n_; ++r) clear_slot(static_cast<std::size_t>(r) * n_ + mod(i, n_));
    const int cj_lo = dj > 0 ? j0_ : nj0 + n_, cj_hi = dj > 0 ? nj0 : j0_ + n_;
    for (int j = cj_lo; j < cj_hi; ++j)
      for (int col = 0; col < n_; ++col)
        clear_slot(static_cast<std::size_t>(mod(j, n_)) * n_ + col);
  }
  i0_ = ni0;
  j0_ = nj0;
  ring_c_ = mod(i0_, n_);
  ring_r_ = mod(j0_, n_);
}

std::uint32_t GlobalMap::supported_bins(std::size_t s, std::uint32_t mask) const {
  const std::uint16_t* h = &hist_[s * params_.hist_bins];
  const int need = params_.min_support_points;
  std::uint32_t out = 0;
  for (std::uint32_t m = mask; m != 0; m &= m - 1) {
    const int b = __builtin_ctz(m);
    if (h[b] >= need) out |= 1u << b;
  }
  return out;
}

bool GlobalMap::known(cv::Point c) const {
  return in_window(c) && !std::isnan(stamp_[slot(c)]);
}

double GlobalMap::log_odds(cv::Point c) const {
  return in_window(c) ? log_odds_[slot(c)] : 0.0;
}

double GlobalMap::occupancy_probability(cv::Point c) const {
  return 1.0 / (1.0 + std::exp(-log_odds(c)));
}

bool GlobalMap::occupied(cv::Point c) const {
  return in_window(c) && log_odds_[slot(c)] > params_.occupied_threshold;
}

std::vector<int> GlobalMap::histogram(cv::Point c) const {
  std::vector<int> out(params_.hist_bins, 0);
  if (!in_window(c)) return out;
  const std::uint16_t* h = &hist_[slot(c) * params_.hist_bins];
  std::copy(h, h + params_.hist_bins, out.begin());
  return out;
}

cv::Vec2d GlobalMap::height_span(cv::Point c) const {
  if (!in_window(c)) return {kNaN, kNaN};
  const std::uint16_t* h = &hist_[slot(c) * params_.hist_bins];
  int fullest = 0;
  for (int b = 0; b < params_.hist_bins; ++b) fullest = std::max<int>(fullest, h[b]);
  const double need =
      std::max<double>(params_.min_support_points, params_.support_fraction * fullest);
  int lo = -1, hi = -1;
  for (int b = 0; b < params_.hist_bins; ++b) {
    if (h[b] < need) continue;
    if (lo < 0) lo = b;
    hi = b;
  }
  if (lo < 0) return {kNaN, kNaN};
  return {bin_bottom(lo), bin_bottom(hi + 1)};
}

double GlobalMap::robust_height(cv::Point c) const {
  return height_span(c)[1];
}

double GlobalMap::last_update(cv::Point c) const {
  return in_window(c) ? stamp_[slot(c)] : kNaN;
}

cv::Mat GlobalMap::occupancy_grid() const {
  cv::Mat m(n_, n_, CV_32FC1);
  for (int r = 0; r < n_; ++r)
    for (int col = 0; col < n_; ++col)
      m.at<float>(r, col) = static_cast<float>(occupancy_probability({i0_ + col, j0_ + r}));
  return m;
}

cv::Mat GlobalMap::occupied_mask() const {
  cv::Mat m(n_, n_, CV_8UC1);
  const float thr = static_cast<float>(params_.occupied_threshold);
  // Locals: the byte stores could alias the members, which would then be read at every cell.
  const int n = n_, ring_c = ring_c_, split = n - ring_c;  // window columns [0, split) sit at
  for (int r = 0; r < n; ++r) {                            // ring columns [ring_c, n)
    const float* ring_row = &log_odds_[window_slot(0, r) - ring_c];
    std::uint8_t* row = m.ptr<std::uint8_t>(r);
    for (int col = 0; col < split; ++col) row[col] = ring_row[ring_c + col] > thr ? 255 : 0;
    for (int col = split; col < n; ++col) row[col] = ring_row[col - split] > thr ? 255 : 0;
  }
  return m;
}

cv::Mat GlobalMap::known_mask() const {
  cv::Mat m(n_, n_, CV_8UC1);
  const int n = n_, ring_c = ring_c_, split = n - ring_c;
  for (int r = 0; r < n; ++r) {
    const double* ring_row = &stamp_[window_slot(0, r) - ring_c];
    std::uint8_t* row = m.ptr<std::uint8_t>(r);
    for (int col = 0; col < split; ++col) row[col] = std::isnan(ring_row[ring_c + col]) ? 0 : 255;
    for (int col = split; col < n; ++col) row[col] = std::isnan(ring_row[col - split]) ? 0 : 255;
  }
  return m;
}

cv::Mat GlobalMap::height_grid() const {
  cv::Mat m(n_, n_, CV_32FC1);
  for (int r = 0; r < n_; ++r)
    for (int col = 0; col < n_; ++col)
      m.at<float>(r, col) = static_cast<float>(robust_height({i0_ + col, j0_ + r}));
  return m;
}

int GlobalMap::occupied_cells() const {
  const float thr = static_cast<float>(params_.occupied_threshold);
  return static_cast<int>(
      std::count_if(log_odds_.begin(), log_odds_.end(), [thr](float l) { return l > thr; }));
}

int GlobalMap::known_cells() const {
  return static_cast<int>(
      std::count_if(stamp_.begin(), stamp_.end(), [](double s) { return !std::isnan(s); }));
}

std::size_t GlobalMap::memory_bytes() const {
  return sizeof(*this) + hist_.capacity() * sizeof(std::uint16_t) +
         log_odds_.capacity() * sizeof(float) + stamp_.capacity() * sizeof(double) +
         bucket_of_.capacity() * sizeof(std::int32_t) +
         cleared_.capacity() * sizeof(std::uint32_t) + buckets_.capacity() * sizeof(Bucket) +
         cleared_list_.capacity() * sizeof(std::int32_t) + share_.capacity() * sizeof(float);
}

}  // namespace uav
