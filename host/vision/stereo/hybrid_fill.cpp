// Low-texture segment fill of the hybrid matcher: run-matched edge evidence, slant-bounded
// RANSAC plane per flat segment.
#include "stereo/hybrid_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "stereo/components.hpp"
#include "stereo/disparity_plane.hpp"
#include "stereo/flat_runs.hpp"
#include "util/parallel.hpp"

namespace uav::stereo {

namespace {

enum Side { kLeft = 0, kRight = 1, kInside = 2 };

struct Evidence {
  float x, y, d;
  int side;
  int other;  // the flat segment just beyond this edge (0 = none: textured surroundings)
};

using Plane = DisparityPlane;

struct Segment {
  std::vector<Evidence> all;  // every edge evidence of the segment
  std::vector<Evidence> ev;   // the evidence of the current fit
  double cx = 0, cy = 0;      // centroid
  int rows = 0;               // height of its bounding box
};

PlaneSample sample_of(const Evidence& e) {
  return {e.x, e.y, e.d};
}

// Least squares d = a x + b y + c over ev[idx]; on one row (column) a slope along x (y) only.
Plane least_squares(const std::vector<Evidence>& ev, const std::vector<int>& idx) {
  return least_squares_plane(
      idx, [&](int i) { return sample_of(ev[i]); }, true);
}

// Scores a plane: inliers, and whether every side with evidence keeps enough of it.
struct Score {
  int inliers = 0;
  bool sides_ok = false;
};

Score score_plane(const Plane& pl, const Segment& s, const int side_count[2],
                  const SegmentFillParams& p) {
  Score sc;
  int side_in[2] = {0, 0};
  for (const Evidence& e : s.ev) {
    if (std::abs(pl.at(e.x, e.y) - e.d) > p.max_residual_px) continue;
    ++sc.inliers;
    if (e.side != kInside) ++side_in[e.side];
  }
  sc.sides_ok = true;
  for (int k = 0; k < 2; ++k)
    if (side_count[k] > 0 && side_in[k] < p.min_side_fraction * side_count[k]) sc.sides_ok = false;
  return sc;
}

bool slant_ok(const Plane& pl, const Segment& s, const SegmentFillParams& p) {
  const double d = pl.at(s.cx, s.cy);
  if (!(d > 0)) return false;
  const double limit = p.max_slant * d / p.focal_px;
  return std::abs(pl.a) <= limit && std::abs(pl.b) <= limit;
}

// The segment's plane, or false when its evidence does not agree on one.
bool segment_plane(const Segment& s, const SegmentFillParams& p, Plane& best) {
  const std::size_t n = s.ev.size();
  if (n < 6) return false;
  int side_count[2] = {0, 0};
  for (const Evidence& e : s.ev)
    if (e.side != kInside) ++side_count[e.side];
  // A side with little evidence (a segment cut by the image border) does not vote.
  for (int& c : side_count)
    if (c < p.min_side_evidence * s.rows) c = 0;
  int best_in = 0;
  auto consider = [&](const Plane& pl) {
    if (!slant_ok(pl, s, p)) return;
    const Score sc = score_plane(pl, s, side_count, p);
    if (sc.sides_ok && sc.inliers > best_in) {
      best_in = sc.inliers;
      best = pl;
    }
  };
  plane_hypotheses(
      n, 128, 0x2545F491u, 16.0, [&](std::size_t k) { return sample_of(s.ev[k]); }, consider);
  if (best_in == 0) return false;
  for (int round = 0; round < 2; ++round) {
    std::vector<int> in;
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(best.at(s.ev[i].x, s.ev[i].y) - s.ev[i].d) <= p.max_residual_px)
        in.push_back(int(i));
    if (in.size() < 3) return false;
    const Plane refit = least_squares(s.ev, in);
    if (!slant_ok(refit, s, p)) break;
    best = refit;
  }
  const Score sc = score_plane(best, s, side_count, p);
  return sc.sides_ok && sc.inliers >= p.min_inlier_fraction * double(n);
}

// Where SAD already gives a smooth answer: valid, with valid right and lower neighbours
// within 1 px (speckle on noise rarely is). CV_8UC1 1 = smooth.
cv::Mat sad_smooth(const cv::Mat& disparity16, short valid_min) {
  const int w = disparity16.cols, h = disparity16.rows;
  cv::Mat out(disparity16.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const short* d = disparity16.ptr<short>(y);
    const short* dn = disparity16.ptr<short>(std::min(y + 1, h - 1));
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      const short r = d[std::min(x + 1, w - 1)];
      o[x] = d[x] >= valid_min && r >= valid_min && dn[x] >= valid_min &&
             std::abs(d[x] - r) <= 16 && std::abs(d[x] - dn[x]) <= 16;
    }
  }
  return out;
}

}  // namespace

SegmentFillPlan plan_low_texture_segments(Runtime& rt, const cv::Mat& left, const cv::Mat& right,
                                          const std::vector<SupportPoint>& pts, int min_disparity,
                                          int num_disparities, const SegmentFillParams& p,
                                          const cv::Mat& matched) {
  if (p.matched_agree_px > 0 && matched.empty())
    throw std::invalid_argument(
        "plan_low_texture_segments: matched_agree_px needs the matched disparity");
  FlatMaskParams fm;
  fm.ksize = p.texture_ksize;
  fm.threshold = p.texture_threshold;
  fm.edge_threshold = p.edge_threshold;
  fm.step_threshold = p.step_threshold;
  cv::Mat flat, right_flat;  // the two views' masks, one task each
  util::parallel_bands(2, 2, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i)
      (i == 0 ? flat : right_flat) = flat_mask(rt, i == 0 ? left : right, fm);
  });
  const int min_px =
      p.min_segment_px > 0 ? p.min_segment_px : std::max(64, left.cols * left.rows / 1536);
  cv::Mat labels;
  std::vector<Component> comps;
  const int n = connected_components4(flat, labels, comps);
  std::vector<Segment> seg(std::size_t(std::max(n, 1)));
  auto wanted = [&](int lab) { return lab > 0 && comps[std::size_t(lab)].area >= min_px; };
  for (int lab = 1; lab < n; ++lab) {
    seg[lab].cx = comps[std::size_t(lab)].centroid.x;
    seg[lab].cy = comps[std::size_t(lab)].centroid.y;
    seg[lab].rows = comps[std::size_t(lab)].box.height;
  }
  const int w = left.cols, h = left.rows, e = p.edge_search_px;
  const short valid_min = short(min_disparity * 16);
  // The flat segment just beyond column x in direction step (within 2 e), 0 if none.
  auto beyond = [&](const int* l, int lab, int x, int step) {
    for (int k = 1; k <= 2 * e; ++k) {
      const int j = x + step * k;
      if (j < 0 || j >= w) break;
      if (l[j] != lab && wanted(l[j])) return l[j];
    }
    return 0;
  };
  // Edge evidence: the end disparities of each row run of a segment, from the run of the
  // right view it matches.
  RunMatchParams rm;
  rm.min_disparity = min_disparity;
  rm.max_disparity = min_disparity + num_disparities - 1;
  rm.intensity_tol = p.run_intensity_tol;
  rm.max_slant = p.max_slant;
  rm.focal_px = p.focal_px;
  // A run end against the dense matcher's own disparity at that pixel (matched_agree_px).
  auto agrees = [&](int y, int x, float d) {
    if (p.matched_agree_px <= 0) return true;
    const short v = matched.ptr<short>(y)[x];
    return v < valid_min || std::abs(float(v) / 16.0f - d) <= p.matched_agree_px;
  };
  std::vector<FlatRun> left_runs, right_runs;
  for (int y = 0; y < h; ++y) {
    const int* l = labels.ptr<int>(y);
    flat_runs(flat, left, y, left_runs);
    flat_runs(right_flat, right, y, right_runs);
    for (const FlatRun& a : left_runs) {
      const int lab = l[a.x0];
      RunMatch m;
      if (!wanted(lab) || !match_flat_run(a, right_runs, w, rm, m)) continue;
      if (m.has_left && agrees(y, a.x0, m.d_left))
        seg[lab].all.push_back({float(a.x0), float(y), m.d_left, kLeft, beyond(l, lab, a.x0, -1)});
      if (m.has_right && agrees(y, a.x1, m.d_right))
        seg[lab].all.push_back({float(a.x1), float(y), m.d_right, kRight, beyond(l, lab, a.x1, 1)});
    }
  }
  // SIFT points on or beside a segment along their row.
  for (const SupportPoint& q : pts) {
    const int x = int(std::lround(q.x)), y = int(std::lround(q.y));
    if (x < 0 || y < 0 || x >= w || y >= h) continue;
    const int* l = labels.ptr<int>(y);
    if (wanted(l[x])) {
      seg[l[x]].all.push_back({q.x, q.y, q.disparity, kInside, 0});
      continue;
    }
    for (int k = 1; k <= e && x + k < w; ++k)
      if (wanted(l[x + k])) {
        seg[l[x + k]].all.push_back({q.x, q.y, q.disparity, kLeft, 0});
        break;
      }
    for (int k = 1; k <= e && x - k >= 0; ++k)
      if (wanted(l[x - k])) {
        seg[l[x - k]].all.push_back({q.x, q.y, q.disparity, kRight, 0});
        break;
      }
  }
  // Pass 1: each segment from the edges it does not share with another flat segment.
  std::vector<Plane> first(seg.size());
  std::vector<char> has_first(seg.size(), 0);
  for (int lab = 1; lab < n; ++lab) {
    if (!wanted(lab)) continue;
    Segment& s = seg[lab];
    for (const Evidence& q : s.all)
      if (!q.other) s.ev.push_back(q);
    has_first[lab] = segment_plane(s, p, first[lab]);
  }
  // Pass 2: a shared edge belongs to the segment whose first plane explains it; one that
  // neither side explains is kept by both.
  auto explains = [&](int lab, const Evidence& q) {
    return has_first[lab] && std::abs(first[lab].at(q.x, q.y) - q.d) <= p.max_residual_px;
  };
  SegmentFillPlan plan;
  plan.min_disparity = min_disparity;
  plan.num_disparities = num_disparities;
  for (int lab = 1; lab < n; ++lab) {
    if (!wanted(lab)) continue;
    Segment& s = seg[lab];
    s.ev.clear();
    for (const Evidence& q : s.all)
      if (!q.other || explains(lab, q) || !explains(q.other, q)) s.ev.push_back(q);
    SegmentFillPlan::Segment planned;
    planned.label = lab;
    planned.box = comps[std::size_t(lab)].box;
    planned.has_plane = segment_plane(s, p, planned.plane);
    plan.segments.push_back(planned);
  }
  plan.labels = labels;
  return plan;
}

int apply_low_texture_segments(const SegmentFillPlan& plan, cv::Mat& disparity16,
                               const SegmentFillParams& p) {
  const short valid_min = short(plan.min_disparity * 16);
  const double lo = plan.min_disparity, hi = plan.min_disparity + plan.num_disparities;
  // A segment is left to the matcher where this share of it is smooth: never when above 1.
  const bool by_smoothness = p.max_sad_smooth <= 1.0;
  const cv::Mat smooth_sad = by_smoothness ? sad_smooth(disparity16, valid_min) : cv::Mat();
  int filled = 0;
  for (const SegmentFillPlan::Segment& g : plan.segments) {
    const int lab = g.label;
    const cv::Rect box = g.box;
    const bool ok = g.has_plane;
    const Plane& pl = g.plane;
    if (!ok && p.keep_unfilled) continue;
    if (by_smoothness) {
      // Where SAD is mostly smooth already it is kept.
      int area = 0, smooth = 0;
      for (int y = box.y; y < box.y + box.height; ++y) {
        const int* l = plan.labels.ptr<int>(y);
        const uchar* m = smooth_sad.ptr<uchar>(y);
        for (int x = box.x; x < box.x + box.width; ++x) {
          area += l[x] == lab;
          smooth += l[x] == lab && m[x];
        }
      }
      if (smooth >= p.max_sad_smooth * area) continue;
    }
    for (int y = box.y; y < box.y + box.height; ++y) {
      const int* l = plan.labels.ptr<int>(y);
      short* d = disparity16.ptr<short>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (l[x] != lab) continue;
        if (!ok) {
          d[x] = short(valid_min - 16);
          continue;
        }
        filled += set_plane_disparity(d[x], pl, x, y, lo, hi);
      }
    }
  }
  return filled;
}

int fill_low_texture_segments(Runtime& rt, cv::Mat& disparity16, const cv::Mat& left,
                              const cv::Mat& right, const std::vector<SupportPoint>& pts,
                              int min_disparity, int num_disparities, const SegmentFillParams& p) {
  const SegmentFillPlan plan = plan_low_texture_segments(rt, left, right, pts, min_disparity,
                                                         num_disparities, p, disparity16);
  return apply_low_texture_segments(plan, disparity16, p);
}

}  // namespace uav::stereo
