// Low-texture segment fill of the hybrid matcher: edge evidence, slant-bounded RANSAC plane.
#include "stereo/hybrid_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "stereo/disparity_plane.hpp"
#include "uav/box_filter.hpp"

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

bool through_three(const Evidence& p0, const Evidence& p1, const Evidence& p2, Plane& out) {
  return plane_through_three(sample_of(p0), sample_of(p1), sample_of(p2), 16.0, out);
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
  // A side with little evidence (image border, SAD's invalid left strip) does not vote.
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
  for (std::size_t k = 0; k < n; k += std::max<std::size_t>(1, n / 48))
    consider(Plane{0, 0, s.ev[k].d});
  std::uint32_t state = 0x2545F491u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return std::size_t(state >> 8) % n;
  };
  for (int it = 0; it < 128; ++it) {
    Plane pl;
    if (through_three(s.ev[next()], s.ev[next()], s.ev[next()], pl)) consider(pl);
  }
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

// Clears `flat` where the 3x3 mean intensity of `left` differs from a 4-neighbour's by more
// than `threshold` grey levels: a step between two flat surfaces of different shade.
void cut_at_steps(Runtime& rt, const cv::Mat& left, int threshold, cv::Mat& flat) {
  cv::Mat grey, mean;
  left.convertTo(grey, CV_32F);
  BoxFilterParams bp;
  bp.ksize = 3;
  box_filter(rt, grey, mean, bp);
  const int w = left.cols, h = left.rows;
  const float t = float(threshold);
  for (int y = 0; y < h; ++y) {
    const float* m = mean.ptr<float>(y);
    const float* up = mean.ptr<float>(std::max(y - 1, 0));
    const float* down = mean.ptr<float>(std::min(y + 1, h - 1));
    uchar* f = flat.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      const float v = m[x];
      const float step = std::max(
          std::max(std::abs(m[std::max(x - 1, 0)] - v), std::abs(m[std::min(x + 1, w - 1)] - v)),
          std::max(std::abs(up[x] - v), std::abs(down[x] - v)));
      if (step > t) f[x] = 0;
    }
  }
}

}  // namespace

int fill_low_texture_segments(Runtime& rt, cv::Mat& disparity16, const cv::Mat& left,
                              const std::vector<SupportPoint>& pts, int min_disparity,
                              int num_disparities, const SegmentFillParams& p) {
  cv::Mat flat = low_texture_mask(rt, left, p.texture_ksize, p.texture_threshold);
  if (p.edge_threshold > 0) flat &= low_texture_mask(rt, left, 3, p.edge_threshold);
  if (p.step_threshold > 0) cut_at_steps(rt, left, p.step_threshold, flat);
  const int min_px =
      p.min_segment_px > 0 ? p.min_segment_px : std::max(64, left.cols * left.rows / 1536);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(flat, labels, stats, centroids, 4, CV_32S);
  std::vector<Segment> seg(std::size_t(std::max(n, 1)));
  auto wanted = [&](int lab) { return lab > 0 && stats.at<int>(lab, cv::CC_STAT_AREA) >= min_px; };
  for (int lab = 1; lab < n; ++lab) {
    seg[lab].cx = centroids.at<double>(lab, 0);
    seg[lab].cy = centroids.at<double>(lab, 1);
    seg[lab].rows = stats.at<int>(lab, cv::CC_STAT_HEIGHT);
  }
  const int w = disparity16.cols, h = disparity16.rows, e = p.edge_search_px;
  const short valid_min = short(min_disparity * 16);
  // Edge evidence at both ends of every row run: the nearest valid SAD pixel outside the run
  // (within e), and the flat segment beyond the edge if one lies within 2 e (a shared edge).
  for (int y = 0; y < h; ++y) {
    const int* l = labels.ptr<int>(y);
    const short* d = disparity16.ptr<short>(y);
    for (int x = 0; x < w;) {
      const int lab = l[x];
      int xe = x;
      while (xe + 1 < w && l[xe + 1] == lab) ++xe;
      if (wanted(lab)) {
        for (int k = x - 1; k >= std::max(0, x - e) && !wanted(l[k]); --k)
          if (d[k] >= valid_min) {
            int other = 0;
            for (int j = k - 1; j >= std::max(0, x - 2 * e) && !other; --j)
              if (wanted(l[j])) other = l[j];
            seg[lab].all.push_back({float(k), float(y), d[k] / 16.0f, kLeft, other});
            break;
          }
        for (int k = xe + 1; k <= std::min(w - 1, xe + e) && !wanted(l[k]); ++k)
          if (d[k] >= valid_min) {
            int other = 0;
            for (int j = k + 1; j <= std::min(w - 1, xe + 2 * e) && !other; ++j)
              if (wanted(l[j])) other = l[j];
            seg[lab].all.push_back({float(k), float(y), d[k] / 16.0f, kRight, other});
            break;
          }
      }
      x = xe + 1;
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
  const double lo = min_disparity, hi = min_disparity + num_disparities;
  const cv::Mat smooth_sad = sad_smooth(disparity16, valid_min);
  int filled = 0;
  for (int lab = 1; lab < n; ++lab) {
    if (!wanted(lab)) continue;
    const cv::Rect box(stats.at<int>(lab, cv::CC_STAT_LEFT), stats.at<int>(lab, cv::CC_STAT_TOP),
                       stats.at<int>(lab, cv::CC_STAT_WIDTH),
                       stats.at<int>(lab, cv::CC_STAT_HEIGHT));
    Segment& s = seg[lab];
    s.ev.clear();
    for (const Evidence& q : s.all)
      if (!q.other || explains(lab, q) || !explains(q.other, q)) s.ev.push_back(q);
    Plane pl;
    const bool ok = segment_plane(s, p, pl);
    if (!ok) continue;
    // Where SAD is mostly smooth already it is kept.
    int area = 0, smooth = 0;
    for (int y = box.y; y < box.y + box.height; ++y) {
      const int* l = labels.ptr<int>(y);
      const uchar* m = smooth_sad.ptr<uchar>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        area += l[x] == lab;
        smooth += l[x] == lab && m[x];
      }
    }
    if (smooth >= p.max_sad_smooth * area) continue;
    for (int y = box.y; y < box.y + box.height; ++y) {
      const int* l = labels.ptr<int>(y);
      short* d = disparity16.ptr<short>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (l[x] != lab) continue;
        const double v = pl.at(x, y);
        if (v <= lo || v > hi) continue;
        d[x] = short(std::lround(v * 16.0));
        ++filled;
      }
    }
  }
  return filled;
}

}  // namespace uav::stereo
