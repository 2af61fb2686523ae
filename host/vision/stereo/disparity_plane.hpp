// A disparity plane d = a x + b y + c over image coordinates: least squares and three-point fits
// shared by the SIFT hole fill and the hybrid matcher's low-texture segment fill.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace uav::stereo {

/// d(x, y) = a x + b y + c, pixels.
struct DisparityPlane {
  double a = 0, b = 0, c = 0;
  double at(double x, double y) const { return a * x + b * y + c; }
};

/// A sample of a plane fit: pixel (x, y) with disparity d.
struct PlaneSample {
  double x, y, d;
};

/// Least-squares plane through the samples samples[idx] (coordinates centred for
/// conditioning). When they are (nearly) collinear the plane is constant (their mean), except
/// with `axis_slopes`: samples on one row then give a slope along x only, on one column a
/// slope along y only. `sample(i)` returns the PlaneSample of index i.
template <class SampleOf>
DisparityPlane least_squares_plane(const std::vector<int>& idx, SampleOf sample, bool axis_slopes) {
  double mx = 0, my = 0, md = 0;
  for (int i : idx) {
    const PlaneSample s = sample(i);
    mx += s.x;
    my += s.y;
    md += s.d;
  }
  const double n = double(idx.size());
  mx /= n;
  my /= n;
  md /= n;
  double sxx = 0, sxy = 0, syy = 0, sxd = 0, syd = 0;
  for (int i : idx) {
    const PlaneSample s = sample(i);
    const double x = s.x - mx, y = s.y - my, d = s.d - md;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
    sxd += x * d;
    syd += y * d;
  }
  DisparityPlane p;
  const double det = sxx * syy - sxy * sxy;
  if (det > 1e-6 * (sxx + syy) * (sxx + syy) && det > 1.0) {
    p.a = (sxd * syy - syd * sxy) / det;
    p.b = (syd * sxx - sxd * sxy) / det;
  } else if (axis_slopes && sxx > 1.0 && syy <= 1e-6 * sxx) {
    p.a = sxd / sxx;
  } else if (axis_slopes && syy > 1.0 && sxx <= 1e-6 * syy) {
    p.b = syd / syy;
  }
  p.c = md - p.a * mx - p.b * my;
  return p;
}

/// The plane through three samples; false when the triangle they span is smaller than
/// min_det / 2 square pixels (nearly collinear).
inline bool plane_through_three(const PlaneSample& p0, const PlaneSample& p1, const PlaneSample& p2,
                                double min_det, DisparityPlane& out) {
  const double x1 = p1.x - p0.x, y1 = p1.y - p0.y, d1 = p1.d - p0.d;
  const double x2 = p2.x - p0.x, y2 = p2.y - p0.y, d2 = p2.d - p0.d;
  const double det = x1 * y2 - x2 * y1;
  if (std::abs(det) < min_det) return false;
  out.a = (d1 * y2 - d2 * y1) / det;
  out.b = (x1 * d2 - x2 * d1) / det;
  out.c = p0.d - out.a * p0.x - out.b * p0.y;
  return true;
}

/// RANSAC hypotheses over n samples (sample(i) returns the PlaneSample of index i): the
/// constant plane of every max(1, n / 48)-th sample, then, when n >= 3, `triples` planes
/// through three samples drawn by a fixed linear congruential generator started at `seed`
/// (near-collinear triples, plane_through_three's min_det, are skipped). The draws are
/// sequenced, so every compiler gives the same hypotheses. Calls consider(plane) for each.
template <class SampleOf, class Consider>
void plane_hypotheses(std::size_t n, int triples, std::uint32_t seed, double min_det,
                      SampleOf sample, Consider consider) {
  for (std::size_t k = 0; k < n; k += std::max<std::size_t>(1, n / 48))
    consider(DisparityPlane{0, 0, sample(k).d});
  if (n < 3) return;
  std::uint32_t state = seed;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return std::size_t(state >> 8) % n;
  };
  for (int it = 0; it < triples; ++it) {
    // Third, second, first: the order GCC gave the earlier nested draws.
    const std::size_t k2 = next(), k1 = next(), k0 = next();
    DisparityPlane pl;
    if (plane_through_three(sample(k0), sample(k1), sample(k2), min_det, pl)) consider(pl);
  }
}

/// Writes the plane's disparity at (x, y) into a x16 disparity pixel when it lies inside
/// (lo, hi] pixels; returns whether it did.
inline bool set_plane_disparity(short& d16, const DisparityPlane& plane, int x, int y, double lo,
                                double hi) {
  const double v = plane.at(x, y);
  if (v <= lo || v > hi) return false;
  d16 = short(std::lround(v * 16.0));
  return true;
}

}  // namespace uav::stereo
