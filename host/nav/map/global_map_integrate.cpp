// GlobalMap::integrate: points -> per-cell buckets -> one 2-D ray traversal per bucket -> hits
// and height-aware misses (the update rule is in uav/global_map.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "uav/error.hpp"
#include "uav/global_map.hpp"

namespace uav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint16_t kHistCap = 4096;
constexpr int kMaxRuns = 16;
constexpr double kSqrt3 = 1.7320508075688772;
/// Window cells between a ray end and the window's edge beyond which the end is inside it
/// whatever the rounding of the exit parameter.
constexpr double kWindowSlack = 1e-3;

/// Bits lo..hi (inclusive, 0 <= lo, hi <= 31) set.
std::uint32_t bit_range(int lo, int hi) {
  const auto upto_hi = static_cast<std::uint32_t>((std::uint64_t{2} << hi) - 1);
  return upto_hi & (0xffffffffu << lo);
}

/// Restricts [t_lo, t_hi] to the t where h0 + t * d >= bound (ge) or <= bound (!ge).
void restrict_linear(double h0, double d, double bound, bool ge, double& t_lo, double& t_hi) {
  const double f0 = ge ? h0 - bound : bound - h0;  // want f0 + t * g >= 0
  const double g = ge ? d : -d;
  if (g == 0) {
    if (f0 < 0) t_hi = -1;
    return;
  }
  const double t = -f0 / g;
  if (g > 0)
    t_lo = std::max(t_lo, t);
  else
    t_hi = std::min(t_hi, t);
}

/// A band point's trust under the taper (see the file comment of uav/global_map.hpp).
double point_trust(double z, double inv_zmax2, double inv_taper) {
  return std::min(1.0, std::max(0.0, (1 - z * z * inv_zmax2) * inv_taper));
}

/// Counts a point in height bin `bin` of histogram h (`bins` long), halving it at the cap.
void add_point(std::uint16_t* h, int bins, int bin) {
  if (++h[bin] >= kHistCap)
    for (int b = 0; b < bins; ++b) h[b] = static_cast<std::uint16_t>(h[b] >> 1);
}

}  // namespace

inline GlobalMap::Bucket& GlobalMap::bucket_at(std::size_t slot, int col, int row) {
  std::int32_t& bi = bucket_of_[slot];
  if (bi < 0) {
    bi = static_cast<std::int32_t>(buckets_.size());
    Bucket b;
    b.col = col;
    b.row = row;
    buckets_.push_back(b);  // capacity: one bucket per window cell, never reallocates
  }
  return buckets_[bi];
}

void GlobalMap::integrate(const std::vector<cv::Vec3f>& points_camera,
                          const Eigen::Isometry3d& camera_to_world, double stamp_s) {
  if (!std::isfinite(stamp_s))
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::integrate: stamp_s must be finite");
  if (!camera_to_world.matrix().allFinite())
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::integrate: camera_to_world must be finite");
  const Eigen::Matrix3d r = camera_to_world.linear();
  const Eigen::Vector3d t = camera_to_world.translation();
  const Eigen::Vector3d e1(e1_[0], e1_[1], e1_[2]), e2(e2_[0], e2_[1], e2_[2]),
      up(up_[0], up_[1], up_[2]);
  // Plane offsets and height offset of a camera-frame point from the camera centre.
  const Eigen::Vector3d ra = r.transpose() * e1, rb = r.transpose() * e2, rh = r.transpose() * up;
  const double a0 = e1.dot(t), b0 = e2.dot(t), h0 = up.dot(t) - params_.ground_height_m;
  recenter_plane(a0, b0);

  const double inv_cell = 1.0 / params_.cell_m;
  const double cam_u = a0 * inv_cell - i0_, cam_v = b0 * inv_cell - j0_;
  const double range2 = params_.max_range_m * params_.max_range_m;
  const double hi_u = n_ - 1e-6;
  const double band_lo = params_.flight_band_min_m, band_hi = params_.flight_band_max_m;
  buckets_.clear();

  const bool spread = sigma_per_z2_ > 0;
  // The loop reads these from registers (its stores could alias the members).
  const HeightBins bins = bins_;
  const double sigma_per_z2 = sigma_per_z2_, max_sigma_depth = max_sigma_depth_;
  const double max_range = params_.max_range_m, min_point_height = params_.min_point_height_m;
  const double area_per_z2 = area_per_z2_;
  // A band point's trust: 1 - (sigma_z / max_sigma) = 1 - (z / z_max)^2, over the taper.
  const bool tapered = spread && params_.trust_taper > 0;
  const double inv_zmax2 = tapered ? 1.0 / (max_sigma_depth * max_sigma_depth) : 0.0;
  const double inv_taper = tapered ? 1.0 / params_.trust_taper : 0.0;
  std::uint16_t* const hist = hist_.data();
  const int hist_bins = params_.hist_bins;
  auto in_band = [&](double h) { return h >= band_lo && h <= band_hi; };
  // A window coordinate kept inside the window.
  auto cell_u = [&](double d) { return std::clamp(d, 0.0, hi_u); };
  const int watch_c = watched_.x - i0_, watch_r = watched_.y - j0_;
  if (watching_) {
    account_ = CellAccount{};
    account_.cell = watched_;
    account_.in_window = in_window(watched_);
  }
  // The point loop, compiled apart for a watched cell (its bookkeeping costs nothing otherwise).
  auto fuse = [&](auto explain) {
    for (const cv::Vec3f& p : points_camera) {
      const double x = p[0], y = p[1], z = p[2];
      const double d2 = x * x + y * y + z * z;
      if (!(d2 > 1e-12) || !std::isfinite(d2)) continue;
      const double du = (ra[0] * x + ra[1] * y + ra[2] * z) * inv_cell;
      const double dv = (rb[0] * x + rb[1] * y + rb[2] * z) * inv_cell;
      const double dh = rh[0] * x + rh[1] * y + rh[2] * z;
      // The point's nodes lie at scales 1 and 1 -+ rel of its ray (rel = sqrt(3) sigma_z / z).
      double rel = spread && z > 0 ? kSqrt3 * z * sigma_per_z2 : 0.0;
      double s = 1.0;  // where the ray ends
      bool is_point = true;
      if (d2 > range2) {
        s = max_range / std::sqrt(d2);
        is_point = false;
      }
      if (z > max_sigma_depth) {
        s = std::min(s, max_sigma_depth / z);
        is_point = false;
      }
      if (h0 + dh < min_point_height) is_point = false;
      if (!is_point) rel = 0;
      // Keep the ray end inside the window (the camera is inside it). Ends well inside it (the
      // common case: the window is wider than the range) skip the exit parameter's divisions.
      const double far_u = cam_u + s * (1 + rel) * du, far_v = cam_v + s * (1 + rel) * dv;
      const bool well_inside = far_u > kWindowSlack && far_u < hi_u - kWindowSlack &&
                               far_v > kWindowSlack && far_v < hi_u - kWindowSlack;
      double s_win = kInf;
      if (!well_inside) {
        if (du > 0) s_win = std::min(s_win, (hi_u - cam_u) / du);
        if (du < 0) s_win = std::min(s_win, -cam_u / du);
        if (dv > 0) s_win = std::min(s_win, (hi_u - cam_v) / dv);
        if (dv < 0) s_win = std::min(s_win, -cam_v / dv);
      }
      if (s_win < s * (1 + rel)) {
        is_point = false;
        rel = 0;
        s = std::min(s, s_win);
      }
      const double s_end = s * (1 - rel);
      const double end_u = cell_u(cam_u + s_end * du), end_v = cell_u(cam_v + s_end * dv);
      const int end_c = static_cast<int>(end_u), end_r = static_cast<int>(end_v);
      const std::size_t end_slot = window_slot(end_c, end_r);
      Bucket& end = bucket_at(end_slot, end_c, end_r);
      ++end.rays;
      end.sum_u += end_u;
      end.sum_v += end_v;
      end.bins |= 1u << bins.of(h0 + s_end * dh);
      if constexpr (decltype(explain)::value) {
        if (static_cast<int>(cell_u(cam_u + du)) == watch_c &&
            static_cast<int>(cell_u(cam_v + dv)) == watch_r)
          note_point(d2 > range2, is_point, z, h0 + dh,
                     tapered && rel != 0 ? point_trust(z, inv_zmax2, inv_taper) : 1.0);
      }
      if (!is_point) continue;
      // An exact point's ray ends where it lies.
      std::size_t at_slot = end_slot;
      Bucket* at_bucket = &end;
      if (rel != 0) {
        const int c = static_cast<int>(cell_u(cam_u + du)),
                  r = static_cast<int>(cell_u(cam_v + dv));
        at_slot = window_slot(c, r);
        at_bucket = &bucket_at(at_slot, c, r);
      }
      Bucket& at = *at_bucket;
      ++at.points;
      const int bin = bins.of(h0 + dh);
      add_point(hist + at_slot * hist_bins, hist_bins, bin);
      const double area = z * z * area_per_z2;  // the point's pixel footprint, m^2
      const bool band = in_band(h0 + dh);
      if (band) at.point_bins |= 1u << bin;
      if (rel == 0) {
        if (band) {
          at.band_sixths += 6;
          at.measured_sixths += 6;
          at.trust_sixths += 6;
          at.band_area += 6 * area;
        }
        continue;
      }
      if (!band) continue;
      const double trust = tapered ? point_trust(z, inv_zmax2, inv_taper) : 1.0;
      at.band_sixths += 4;
      at.measured_sixths += 4;
      at.trust_sixths += 4 * trust;
      at.spread_trust += trust;
      at.band_area += 4 * area;
      ++at.spread_n;
      at.spread_du += du;
      at.spread_dv += dv;
      at.spread_dh += dh;
      at.spread_z += z;
      at.spread_z4 += z * z * z * z;
      at.spread_area += area;
    }
  };
  if (watching_ && account_.in_window)
    fuse(std::true_type{});
  else
    fuse(std::false_type{});
  spread_buckets(cam_u, cam_v, h0);
  if (params_.min_neighbour_share > 0) mark_tails();
  for (const Bucket& bk : buckets_) cast(bk, cam_u, cam_v, h0);
  if (!(watching_ && account_.in_window)) {
    apply_evidence(stamp_s);
    return;
  }
  const std::size_t watched_slot = window_slot(watch_c, watch_r);
  note_verdict(watched_slot);
  apply_evidence(stamp_s);
  account_.log_odds_after = log_odds_[watched_slot];
}

void GlobalMap::spread_buckets(double cam_u, double cam_v, double cam_h) {
  const double hi_u = n_ - 1e-6;
  auto cell_u = [&](double d) { return static_cast<int>(std::clamp(d, 0.0, hi_u)); };
  const std::size_t measured = buckets_.size();  // node buckets added below hold no spread points
  for (std::size_t i = 0; i < measured; ++i) {
    const Bucket bk = buckets_[i];
    if (bk.spread_n == 0) continue;
    // The mean of n points is uncertain by sqrt(sum sigma_z^2) / n along the mean ray.
    const double n = bk.spread_n, z = bk.spread_z / n;
    const double rel = kSqrt3 * sigma_per_z2_ * std::sqrt(bk.spread_z4) / (n * z);
    const double du = bk.spread_du / n, dv = bk.spread_dv / n, dh = bk.spread_dh / n;
    for (const double k : {1 - rel, 1 + rel}) {
      const double h = cam_h + k * dh;
      if (h < params_.flight_band_min_m || h > params_.flight_band_max_m) continue;
      const int c = cell_u(cam_u + k * du), r = cell_u(cam_v + k * dv);
      Bucket& b = bucket_at(window_slot(c, r), c, r);
      if (watching_ && c == watched_.x - i0_ && r == watched_.y - j0_)
        account_.nodes.push_back(
            {cv::Point(bk.col + i0_, bk.row + j0_), bk.spread_n, z, k, bk.spread_trust});
      b.band_sixths += bk.spread_n;
      b.trust_sixths += bk.spread_trust;
      b.band_area += k * k * bk.spread_area;
    }
  }
}

int GlobalMap::densest_neighbour(const Bucket& bk) const {
  int densest = 0;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const int c = bk.col + dc, r = bk.row + dr;
      if ((dc == 0 && dr == 0) || c < 0 || r < 0 || c >= n_ || r >= n_) continue;
      const std::int32_t bi = bucket_of_[window_slot(c, r)];
      if (bi >= 0) densest = std::max(densest, buckets_[bi].band_sixths);
    }
  return densest;
}

void GlobalMap::mark_tails() {
  for (Bucket& bk : buckets_) {
    if (bk.band_sixths == 0) continue;
    const int densest = densest_neighbour(bk);
    // Hysteresis: an occupied cell stays a hit down to half the share.
    const std::size_t sl = window_slot(bk.col, bk.row);
    const bool occupied = log_odds_[sl] > params_.occupied_threshold;
    const double need = (occupied ? params_.tail_hysteresis : 1.0) * params_.min_neighbour_share;
    if (share_.empty()) {
      bk.tail = bk.band_sixths < need * densest;
      continue;
    }
    // The running share (this frame's capped at 1: a cell denser than its neighbours).
    const double now = densest > bk.band_sixths ? double(bk.band_sixths) / densest : 1.0;
    const float before = share_[sl];
    const double m = params_.tail_memory;
    share_[sl] = static_cast<float>(std::isnan(before) ? now : m * before + (1 - m) * now);
    bk.tail = share_[sl] < need;
  }
}

void GlobalMap::cast(const Bucket& bk, double cam_u, double cam_v, double cam_h) {
  // Runs of consecutive height bins of the ray ends: each run is a fan of rays from the camera.
  double run_lo[kMaxRuns], run_hi[kMaxRuns];
  int runs = 0;
  for (int b = 0; b < params_.hist_bins && runs < kMaxRuns;) {
    if (!(bk.bins >> b & 1u)) {
      ++b;
      continue;
    }
    int e = b;
    while (e + 1 < params_.hist_bins && (bk.bins >> (e + 1) & 1u)) ++e;
    run_lo[runs] = bin_bottom(b);
    run_hi[runs] = bin_bottom(e + 1);
    ++runs;
    b = e + 1;
  }
  if (runs == 0 || bk.rays == 0) return;
  const double band_lo = params_.flight_band_min_m, band_hi = params_.flight_band_max_m;
  // The part of the fan inside the band: highest ray >= band_lo and lowest ray <= band_hi.
  double t_lo = 0, t_hi = 1;
  restrict_linear(cam_h, run_hi[runs - 1] - cam_h, band_lo, true, t_lo, t_hi);
  restrict_linear(cam_h, run_lo[0] - cam_h, band_hi, false, t_lo, t_hi);
  if (!(t_lo < t_hi)) return;

  const bool hit = is_hit(bk);
  const double end_u = bk.sum_u / bk.rays, end_v = bk.sum_v / bk.rays;
  const double du = end_u - cam_u, dv = end_v - cam_v;
  const double len = std::sqrt(du * du + dv * dv);
  int c = static_cast<int>(std::floor(cam_u + t_lo * du));
  int r = static_cast<int>(std::floor(cam_v + t_lo * dv));
  const int step_c = du > 0 ? 1 : -1, step_r = dv > 0 ? 1 : -1;
  double tmax_c = du > 0 ? (c + 1 - cam_u) / du : du < 0 ? (c - cam_u) / du : kInf;
  double tmax_r = dv > 0 ? (r + 1 - cam_v) / dv : dv < 0 ? (r - cam_v) / dv : kInf;
  const double tdelta_c = du != 0 ? 1.0 / std::abs(du) : kInf;
  const double tdelta_r = dv != 0 ? 1.0 / std::abs(dv) : kInf;
  const double min_cross = params_.min_crossing_cells;
  const bool count_passes = params_.max_pass_ratio > 0;
  // The ring column and row of window cell (c, r), stepped with the traversal.
  if (c < 0 || r < 0 || c >= n_ || r >= n_) return;
  int ring_c = ring_c_ + c, ring_r = ring_r_ + r;
  if (ring_c >= n_) ring_c -= n_;
  if (ring_r >= n_) ring_r -= n_;
  const std::size_t n = static_cast<std::size_t>(n_);
  // Over a crossing [t0, t1] a fan's lowest ray (h = cam_h + t slope_lo) is lowest at t1 where it
  // descends, else at t0; its highest ray is highest at t1 where it climbs (h is monotone in t,
  // rounded too).
  double slope_lo[kMaxRuns], slope_hi[kMaxRuns];
  bool lo_at_t1[kMaxRuns], hi_at_t1[kMaxRuns];
  for (int k = 0; k < runs; ++k) {
    slope_lo[k] = run_lo[k] - cam_h;
    slope_hi[k] = run_hi[k] - cam_h;
    lo_at_t1[k] = slope_lo[k] < 0;
    hi_at_t1[k] = slope_hi[k] > 0;
  }
  // The loop reads these from registers (its stores could alias the members).
  const HeightBins bins = bins_;
  const int n_cells = n_, end_col = bk.col, end_row = bk.row, rays = bk.rays;
  const std::uint32_t band = band_bins_;
  std::uint32_t* const cleared = cleared_.data();
  std::int32_t* const cleared_list = cleared_list_.data();
  std::size_t cleared_count = cleared_count_;
  // The traversal, compiled apart for a single fan (its heights then stay in registers).
  auto traverse = [&](auto fixed_runs) {
    const int fans = fixed_runs.value > 0 ? fixed_runs.value : runs;
    double t0 = t_lo;
    bool first = true;
    for (;;) {
      const double t_next = std::min(tmax_c, tmax_r);
      const bool last = t_next >= t_hi;
      const double t1 = last ? t_hi : t_next;
      const bool is_end = c == end_col && r == end_row;
      const bool grazed = !first && !last && (t1 - t0) * len < min_cross;
      if (!(hit && is_end) && !grazed) {
        std::uint32_t mask = 0;
        for (int k = 0; k < fans; ++k) {
          const double hmin = std::max(band_lo, cam_h + (lo_at_t1[k] ? t1 : t0) * slope_lo[k]);
          const double hmax = std::min(band_hi, cam_h + (hi_at_t1[k] ? t1 : t0) * slope_hi[k]);
          const std::uint32_t bits = bit_range(bins.of(hmin), bins.of(hmax));
          mask |= hmin < hmax ? bits : 0u;
        }
        mask &= band;
        if (mask) {
          const std::size_t sl =
              static_cast<std::size_t>(ring_r) * n + static_cast<std::size_t>(ring_c);
          if (cleared[sl] == 0) cleared_list[cleared_count++] = static_cast<std::int32_t>(sl);
          cleared[sl] |= mask;
          // Rays that went on through a cell at the heights of its points: it did not stop them.
          // The fan's rays count in the share of its heights there that the points hold, and only
          // where the fan's line crosses the cell by half a cell or more (not past a corner).
          const std::int32_t bi =
              count_passes && !is_end && (t1 - t0) * len >= 0.5 ? bucket_of_[sl] : -1;
          if (bi >= 0) {
            const int both = __builtin_popcount(buckets_[bi].point_bins & mask);
            if (both > 0) buckets_[bi].passes += rays * both / __builtin_popcount(mask);
          }
        }
      }
      if (last) break;
      if (tmax_c < tmax_r) {
        c += step_c;
        if (c < 0 || c >= n_cells) break;
        ring_c += step_c;
        ring_c = ring_c < 0 ? n_cells - 1 : (ring_c >= n_cells ? 0 : ring_c);
        tmax_c += tdelta_c;
      } else {
        r += step_r;
        if (r < 0 || r >= n_cells) break;
        ring_r += step_r;
        ring_r = ring_r < 0 ? n_cells - 1 : (ring_r >= n_cells ? 0 : ring_r);
        tmax_r += tdelta_r;
      }
      t0 = t_next;
      first = false;
    }
  };
  if (runs == 1)
    traverse(std::integral_constant<int, 1>{});
  else
    traverse(std::integral_constant<int, 0>{});
  cleared_count_ = cleared_count;
}

void GlobalMap::apply_evidence(double stamp_s) {
  const float hit = static_cast<float>(params_.log_odds_hit);
  const float miss = static_cast<float>(params_.log_odds_miss);
  const float lo = static_cast<float>(params_.clamp_min),
              hi = static_cast<float>(params_.clamp_max);
  for (const Bucket& bk : buckets_) {
    const std::size_t sl = window_slot(bk.col, bk.row);
    if (is_hit(bk)) log_odds_[sl] = std::min(hi, log_odds_[sl] + hit);
    if (bk.points > 0 || bk.band_sixths > 0) stamp_[sl] = stamp_s;
  }
  for (std::size_t k = 0; k < cleared_count_; ++k) {
    const std::size_t sl = static_cast<std::size_t>(cleared_list_[k]);
    const std::uint32_t seen = cleared_[sl];
    cleared_[sl] = 0;
    stamp_[sl] = stamp_s;
    const std::int32_t bi = bucket_of_[sl];
    if (bi >= 0 && (is_hit(buckets_[bi]) || holds(buckets_[bi]))) continue;
    const std::uint32_t support = supported_bins(sl, band_bins_);
    if (support != 0 && (seen & support) == 0) continue;
    log_odds_[sl] = std::max(lo, log_odds_[sl] + miss);
    // The band evidence decays with the belief.
    std::uint16_t* h = &hist_[sl * params_.hist_bins];
    for (std::uint32_t m = band_bins_; m != 0; m &= m - 1) {
      const int b = __builtin_ctz(m);
      h[b] = static_cast<std::uint16_t>(h[b] >> 1);
    }
  }
  cleared_count_ = 0;
  for (const Bucket& bk : buckets_) bucket_of_[window_slot(bk.col, bk.row)] = -1;
  buckets_.clear();
}

}  // namespace uav
