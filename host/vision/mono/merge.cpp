// The MOPS/SIFT merge (Lee et al., equations 4-6): outlines from clustered MOPS points and
// from the silhouettes of flat faces, interior distance from the points inside them, shape
// class from DM vs DS.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "ground_points.hpp"
#include "mono/near_rows.hpp"
#include "mono/point_clusters.hpp"
#include "uav/mono_detector.hpp"
#include "util/parallel_tasks.hpp"

namespace uav {

const char* to_string(ObstacleKind k) noexcept {
  switch (k) {
    case ObstacleKind::Closed:
      return "closed";
    case ObstacleKind::Convex:
      return "convex";
    case ObstacleKind::Concave:
      return "concave";
    case ObstacleKind::Open:
      return "open";
  }
  return "?";
}

ObstacleKind kind_from_distances(double dm, double ds, const MonoParams& p) {
  const double diff = std::abs(dm - ds), t1 = p.t1_ratio * dm, t2 = p.t2_ratio * dm;
  if (diff <= t1) return ObstacleKind::Closed;
  if (diff <= t2) return ds < dm ? ObstacleKind::Convex : ObstacleKind::Concave;
  return ds > dm ? ObstacleKind::Open : ObstacleKind::Convex;
}

std::vector<cv::Point2f> interior_region(const MonoObstacle& o, const MonoParams& p) {
  const cv::Moments mo = cv::moments(o.outline);
  const cv::Point2f c(float(mo.m10 / mo.m00), float(mo.m01 / mo.m00));
  std::vector<cv::Point2f> inner;
  for (auto& q : o.outline) inner.push_back(c + (q - c) * float(p.interior_shrink));
  return inner;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

bool similar_depth(double za, double zb, double ratio) {
  return std::max(za, zb) <= std::min(za, zb) * (1.0 + ratio);
}

// groups_of_pairs over the pairs i < j, in that order, linked by `linked(i, j)` (inlined: it
// runs for every pair).
template <class Linked>
std::vector<int> groups(std::size_t n, const Linked& linked) {
  return mono::groups_of_pairs(n, [&](const auto& unite) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (linked(i, j)) unite(i, j);
  });
}

// Each cluster (label) of `pts`: its label, pixel box and depths; `index` maps a point to its
// cluster.
struct Boxes {
  std::vector<int> roots, index;
  std::vector<cv::Point2f> lo, hi;  ///< box corners
  std::vector<std::vector<double>> z;
};

Boxes cluster_boxes(const std::vector<MonoPoint>& pts, const std::vector<int>& label) {
  Boxes b;
  b.roots = label;
  std::sort(b.roots.begin(), b.roots.end());
  b.roots.erase(std::unique(b.roots.begin(), b.roots.end()), b.roots.end());
  auto& lo = b.lo;
  auto& hi = b.hi;
  lo.assign(b.roots.size(), {1e30f, 1e30f});
  hi.assign(b.roots.size(), {-1e30f, -1e30f});
  b.z.resize(b.roots.size());
  b.index.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int k = int(std::lower_bound(b.roots.begin(), b.roots.end(), label[i]) - b.roots.begin());
    b.index[i] = k;
    lo[k] = {std::min(lo[k].x, pts[i].pixel.x), std::min(lo[k].y, pts[i].pixel.y)};
    hi[k] = {std::max(hi[k].x, pts[i].pixel.x), std::max(hi[k].y, pts[i].pixel.y)};
    b.z[k].push_back(pts[i].point.z);
  }
  return b;
}

// The horizontal and vertical gaps between clusters i of a and j of b (0 where their boxes
// overlap along that axis).
cv::Point2f box_gaps(const Boxes& a, std::size_t i, const Boxes& b, std::size_t j) {
  return {std::max({0.0f, a.lo[i].x - b.hi[j].x, b.lo[j].x - a.hi[i].x}),
          std::max({0.0f, a.lo[i].y - b.hi[j].y, b.lo[j].y - a.hi[i].y})};
}

// The larger of the two.
float box_gap(const Boxes& a, std::size_t i, const Boxes& b, std::size_t j) {
  const cv::Point2f d = box_gaps(a, i, b, j);
  return std::max(d.x, d.y);
}

// Clusters that are parts of one outline (a frame's posts and beams, split where a bar has no
// points): at least 3 points each, median depths within cluster_depth_ratio, boxes at most
// part_gap_px apart. Returns the joined labels.
std::vector<int> join_parts(const std::vector<MonoPoint>& pts, const std::vector<int>& label,
                            const MonoParams& p) {
  const Boxes b = cluster_boxes(pts, label);
  std::vector<double> zm(b.roots.size());
  for (std::size_t k = 0; k < b.roots.size(); ++k) zm[k] = median(b.z[k]);
  const std::vector<int> part = groups(b.roots.size(), [&](std::size_t i, std::size_t j) {
    if (b.z[i].size() < 3 || b.z[j].size() < 3) return false;
    return box_gap(b, i, b, j) <= float(p.part_gap_px) &&
           similar_depth(zm[i], zm[j], p.cluster_depth_ratio);
  });
  std::vector<int> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = part[b.index[i]];
  return out;
}

// Clusters too small for an outline of their own (fewer than min_outline_points: the few
// points a frame's weakly textured beam or posts yield over the wall, split off by the gaps
// between them) join the outline (a cluster of at least min_outline_points) of median depth
// within cluster_depth_ratio of theirs that is nearest: straight above or below it (sharing
// its columns) by at most the larger of part_gap_px and the outline's larger side before it
// grew (a frame's posts rise from its sill as far as the frame is wide or tall), beside it
// (sharing its rows) by at most cluster_px (what stands beside an outline at its depth is as
// likely another obstacle, e.g. a near box's receding side face, as more of it), never off a
// corner. The nearest first, the outline's box growing with each, so a post's points chain up
// to its beam.
std::vector<int> attach_fragments(const std::vector<MonoPoint>& pts, const std::vector<int>& label,
                                  const MonoParams& p) {
  Boxes b = cluster_boxes(pts, label);
  const std::size_t n = b.roots.size();
  std::vector<double> zm(n);
  std::vector<float> reach(n, 0.0f);  // outlines only: how far above or below a fragment may lie
  std::vector<std::size_t> to(n);
  std::iota(to.begin(), to.end(), std::size_t(0));
  for (std::size_t k = 0; k < n; ++k) {
    zm[k] = median(b.z[k]);
    if (int(b.z[k].size()) >= p.min_outline_points)
      reach[k] = std::max({float(p.part_gap_px), b.hi[k].x - b.lo[k].x, b.hi[k].y - b.lo[k].y});
  }
  std::vector<bool> loose(n);
  for (std::size_t k = 0; k < n; ++k) loose[k] = reach[k] == 0.0f;
  for (;;) {
    float best = 1e30f;
    std::size_t frag = n, into = n;
    for (std::size_t f = 0; f < n; ++f)
      for (std::size_t o = 0; o < n && loose[f]; ++o) {
        if (reach[o] == 0.0f || !similar_depth(zm[f], zm[o], p.cluster_depth_ratio)) continue;
        const cv::Point2f d = box_gaps(b, f, b, o);
        const bool near =
            (d.x == 0.0f && d.y <= reach[o]) || (d.y == 0.0f && d.x <= float(p.cluster_px));
        if (near && std::max(d.x, d.y) < best) {
          best = std::max(d.x, d.y);
          frag = f;
          into = o;
        }
      }
    if (frag == n) break;
    loose[frag] = false;
    to[frag] = into;
    b.lo[into] = {std::min(b.lo[into].x, b.lo[frag].x), std::min(b.lo[into].y, b.lo[frag].y)};
    b.hi[into] = {std::max(b.hi[into].x, b.hi[frag].x), std::max(b.hi[into].y, b.hi[frag].y)};
  }
  std::vector<int> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = b.roots[to[b.index[i]]];
  return out;
}

// Obstacles before a wall that its cluster took: far ahead, a pixel of matching error moves a
// point's depth by 10-20 %, and such noisy depths chain a far box's points to the wall's. In a
// cluster of at least 4 min_outline_points points, a point whose kFrontNeighbours or more
// neighbours in the cluster within cluster_px / 2 have a median depth nearer than the cluster's
// median by T2 (z (1 + t2_ratio) < the median), and whose own depth lies nearer to theirs than
// to the cluster's (in ratio), is in front of it; the front points linked within
// cluster_px / 2 form a cluster of their own where at least min_outline_points of them do,
// with the cluster's other points inside their box (the obstacle's noisiest points: the wall
// behind it is hidden).
constexpr int kFrontNeighbours = 4;

std::vector<int> split_front(const std::vector<MonoPoint>& pts, std::vector<int> label,
                             const MonoParams& p) {
  const Boxes b = cluster_boxes(pts, label);
  const float r2 = float(0.25 * p.cluster_px * p.cluster_px);
  int next = int(pts.size());  // above every label in use
  for (std::size_t k = 0; k < b.roots.size(); ++k) {
    if (int(b.z[k].size()) < 4 * p.min_outline_points) continue;
    const double zm = median(b.z[k]);
    std::vector<std::size_t> members, front;
    std::vector<float> mx, my;  // the members' pixels, for the near test of one against all
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (b.index[i] == int(k)) {
        members.push_back(i);
        mx.push_back(pts[i].pixel.x);
        my.push_back(pts[i].pixel.y);
      }
    std::vector<std::uint8_t> near(members.size());
    std::vector<double> z;
    for (std::size_t a = 0; a < members.size(); ++a) {
      const std::size_t i = members[a];
      mono::near_pixels(mx.data(), my.data(), mx[a], my[a], r2, int(members.size()), near.data());
      z.clear();
      for (std::size_t c = 0; c < members.size(); ++c)
        if (near[c]) z.push_back(pts[members[c]].point.z);
      if (int(z.size()) <= kFrontNeighbours) continue;
      const double local = median(z), zi = pts[i].point.z;
      if (local * (1.0 + p.t2_ratio) < zm && std::abs(std::log(zi / local)) < std::log(zm / zi))
        front.push_back(i);
    }
    const std::vector<int> part = groups(front.size(), [&](std::size_t i, std::size_t j) {
      const cv::Point2f d = pts[front[i]].pixel - pts[front[j]].pixel;
      return d.dot(d) <= r2;
    });
    for (std::size_t g = 0; g < front.size(); ++g) {
      if (part[g] != int(g) || std::count(part.begin(), part.end(), int(g)) < p.min_outline_points)
        continue;
      cv::Point2f lo(1e30f, 1e30f), hi(-1e30f, -1e30f);
      for (std::size_t i = 0; i < front.size(); ++i)
        if (part[i] == int(g)) {
          const cv::Point2f q = pts[front[i]].pixel;
          lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
          hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
        }
      for (std::size_t i : members) {  // with its noisiest points, inside the front points' box
        const cv::Point2f q = pts[i].pixel;
        if (q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y) label[i] = next;
      }
      ++next;
    }
  }
  return label;
}

// Two obstacles side by side that one cluster took: a pole 17 % deeper than the frame beside
// it is within cluster_depth_ratio of the frame's noisiest points, which chain the two, and the
// frame's hull then spills over the pole and the background between (its interior sweep then
// sees the frame's own post). A vertical cut between two of a cluster's points at most
// cluster_px / 2 apart splits it where the depth steps there:
// * the median depths of its two sides differ by more than T1, each side holding at least
//   2 min_outline_points points (far ahead a step of T1 is about a pixel of matching error:
//   fewer points, e.g. a far box's front face and the stray points at its edge, are no
//   evidence of two obstacles);
// * so do those of the points within cluster_px / 2 of the cut on either side (at least
//   min_outline_points each), the strips;
// * and the kAdjacent points nearest the cut on either side differ by at least half the
//   strips' step, the same way. A box's receding side face ramps away from its front's
//   depth: its points next to the cut are at the front's depth.
// The cut of the largest strips' step splits, once per cluster; its side of fewer points gets a
// label of its own.
constexpr std::size_t kAdjacent = 5;

std::vector<int> split_beside(const std::vector<MonoPoint>& pts, std::vector<int> label,
                              const MonoParams& p) {
  if (label.empty()) return label;
  const Boxes b = cluster_boxes(pts, label);
  int next = *std::max_element(label.begin(), label.end()) + 1;
  std::vector<std::size_t> m;  // a cluster's points, by column
  std::vector<double> zs;
  auto depth = [&](std::size_t from, std::size_t to) {  // the median depth of m[from, to)
    zs.clear();
    for (std::size_t i = from; i < to; ++i) zs.push_back(pts[m[i]].point.z);
    return median(zs);
  };
  auto first_right_of = [&](float x) {  // the first of m right of column x
    return std::size_t(std::partition_point(m.begin(), m.end(),
                                            [&](std::size_t i) { return pts[i].pixel.x < x; }) -
                       m.begin());
  };
  const std::size_t least = std::size_t(std::max(p.min_outline_points, int(kAdjacent))),
                    side = 2 * least;
  const double t1 = std::log(1.0 + p.t1_ratio);
  const float strip = 0.5f * float(p.cluster_px);
  for (std::size_t k = 0; k < b.roots.size(); ++k) {
    const std::size_t n = b.z[k].size();
    if (n < 2 * side) continue;
    m.clear();
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (b.index[i] == int(k)) m.push_back(i);
    std::sort(m.begin(), m.end(),
              [&](std::size_t i, std::size_t j) { return pts[i].pixel.x < pts[j].pixel.x; });
    double best = t1;
    std::size_t cut = 0;
    for (std::size_t c = side; c + side <= n; ++c) {
      const float xl = pts[m[c - 1]].pixel.x, xr = pts[m[c]].pixel.x;
      if (xr <= xl || xr - xl > strip) continue;
      const std::size_t lo = first_right_of(xl - strip), hi = first_right_of(xr + strip);
      if (c - lo < least || hi - c < least) continue;
      const double step = std::log(depth(c, hi) / depth(lo, c));
      if (std::abs(step) <= best) continue;
      const double next_to = std::log(depth(c, c + kAdjacent) / depth(c - kAdjacent, c));
      const double whole = std::log(depth(c, n) / depth(0, c));
      if (std::abs(whole) > t1 && whole * step > 0 && next_to * step >= 0.5 * step * step) {
        best = std::abs(step);
        cut = c;
      }
    }
    if (cut == 0) continue;
    const bool right = 2 * cut > n;  // the side of fewer points
    for (std::size_t i = right ? cut : 0; i < (right ? n : cut); ++i) label[m[i]] = next;
    ++next;
  }
  return label;
}

// The ground plane (n, d; zeros when none) and whether x lies on or below it.
bool on_ground(const cv::Point3d& x, const cv::Vec4d& g, const MonoParams& p) {
  if (g[3] <= 0) return false;
  return mono::ground_depth_residual(x, g) >=
         -(p.ground_tolerance_m + p.ground_tolerance_ratio * x.z);
}

// An obstacle over `outline_px` whose distance comes from `pts` (the outline's 3-D points);
// false when the outline has no area.
bool make_obstacle(const std::vector<cv::Point2f>& outline_px, const std::vector<cv::Point3d>& pts,
                   MonoObstacle& o) {
  cv::convexHull(outline_px, o.outline);
  if (pts.empty() || cv::contourArea(o.outline) < 1.0) return false;  // collinear: no outline
  std::vector<double> z;
  cv::Vec3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300), sum(0, 0, 0);
  for (const auto& x : pts) {
    z.push_back(x.z);
    const cv::Vec3d q(x.x, x.y, x.z);
    sum += q;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], q[k]);
      hi[k] = std::max(hi[k], q[k]);
    }
  }
  o.outline_distance_m = median(z);
  o.outline_points = int(pts.size());
  o.centroid_m = sum / double(pts.size());
  o.size_m = hi - lo;
  o.bbox_px = cv::boundingRect(o.outline);
  return true;
}

// Whether the outline's points bound q on three sides: with the sides right, down, left and up
// (the 90-degree sector about each direction), a side *passes* q where its points lie on both
// sides of q's row (right, left) or column (down, up), and q is bound when both up and down pass
// (a frame's sill and beam, its posts without points), or two adjacent sides pass and some point
// lies in the quadrant opposite their corner (a frame's post and sill, and a point of its far
// corner where its other bars gave no more). The top and the foot of a pole seen from a point
// beside it lie on the pole's side of that point's column: a pole passes it on one side only,
// and a pole with a few stray points at its depth below its side has nothing opposite them.
bool bound_on_three_sides(cv::Point2f q, const std::vector<cv::Point2f>& outline) {
  bool before[4] = {false, false, false, false}, after[4] = {false, false, false, false};
  bool quadrant[4] = {false, false, false, false};  // right-down, down-left, left-up, up-right
  for (const cv::Point2f& o : outline) {
    const cv::Point2f d = o - q;
    if (d.x == 0.0f || d.y == 0.0f) continue;
    const bool across = std::abs(d.x) >= std::abs(d.y);  // right or left: across q's row
    const int side = across ? (d.x > 0 ? 0 : 2) : (d.y > 0 ? 1 : 3);
    const float along = across ? d.y : d.x;  // which side of q's row or column
    before[side] = before[side] || along < 0;
    after[side] = after[side] || along > 0;
    quadrant[d.y > 0 ? (d.x > 0 ? 0 : 1) : (d.x < 0 ? 2 : 3)] = true;
  }
  bool passes[4];
  for (int k = 0; k < 4; ++k) passes[k] = before[k] && after[k];
  if (passes[1] && passes[3]) return true;
  for (int k = 0; k < 4; ++k)
    if (passes[k] && passes[(k + 1) % 4] && quadrant[(k + 2) % 4]) return true;
  return false;
}

// Whether the outline's points surround q: seen from q, no angular gap between the directions
// of its points with at least kDenseNeighbours others within kDenseRadiusPx exceeds
// kMaxEnclosureGapDeg (a frame's bars all around its hole), or some lie within 45 degrees of
// either horizontal direction (a frame's two posts, its beam or sill without points), or its
// points bound q on three sides (bound_on_three_sides); the directions of an image border the
// outline's box reaches count as covered (`image` empty: none does). Background beside a pole,
// inside a hull that spilled past it over a few stray or ground points at its depth, sees the
// pole on one side only.
constexpr double kMaxEnclosureGapDeg = 135;
constexpr float kDenseRadiusPx = 30;
constexpr int kDenseNeighbours = 1;

bool surrounded(cv::Point2f q, const std::vector<cv::Point2f>& outline, const cv::Rect2d& box,
                cv::Size image) {
  if (bound_on_three_sides(q, outline)) return true;
  std::vector<double> deg;  // directions from q, image axes (0: right, 90: down)
  for (const cv::Point2f& o : outline) {
    int near = 0;
    for (const cv::Point2f& n : outline) {
      const cv::Point2f d = n - o;
      near += d.dot(d) <= kDenseRadiusPx * kDenseRadiusPx;
    }
    if (o != q && near > kDenseNeighbours)
      deg.push_back(std::atan2(o.y - q.y, o.x - q.x) * 180.0 / CV_PI);
  }
  if (image.width > 0) {
    // A border the box reaches covers the quarter of directions towards it.
    const bool borders[4] = {box.br().x >= image.width - 3, box.br().y >= image.height - 3,
                             box.x <= 2, box.y <= 2};  // right, down, left, up
    for (int k = 0; k < 4; ++k)
      if (borders[k])
        for (double a = -45; a <= 45; a += 15) deg.push_back(90.0 * k + a);
  }
  if (deg.empty()) return false;
  for (double& a : deg) a = std::fmod(a + 360.0, 360.0);
  std::sort(deg.begin(), deg.end());
  double gap = deg.front() + 360.0 - deg.back();
  bool left = false, right = false;  // within 45 degrees of either horizontal
  for (std::size_t i = 0; i < deg.size(); ++i) {
    if (i > 0) gap = std::max(gap, deg[i] - deg[i - 1]);
    left = left || (deg[i] >= 135 && deg[i] <= 225);
    right = right || deg[i] <= 45 || deg[i] >= 315;
  }
  return gap <= kMaxEnclosureGapDeg || (left && right);
}

// Interior points (in interior_region) and the shape class from DM vs DS. With the outline's
// points (`outline`, a MOPS cluster), points beyond T2 behind DM count only when the outline
// surrounds most of them: one sees background through a frame between its bars, while
// background beside an obstacle is inside a hull only where it spilled over it (ground or
// stray points at the obstacle's depth off to one side); then they are all beside_points, and
// otherwise the few it does not surround are. `coarse` (other clusters' points near the epipole)
// add to the points seen through where they lie behind DM by T2 even one pixel of matching error
// nearer (z / (1 + u) with u their depth_uncertainty: the farther the outline, the nearer its DM
// to the background and the more precise the points that can tell them apart) and the outline
// surrounds them, when at least min_outline_points of them do: the background of a frame's hole
// near the epipole, which the triangulation cannot range. They are never evidence of a face at
// DM, nor beside it.
void classify(MonoObstacle& o, const std::vector<const MonoPoint*>& candidates, const MonoParams& p,
              const std::vector<cv::Point2f>* outline = nullptr, cv::Size image = {},
              const std::vector<const MonoPoint*>& coarse = {}) {
  const std::vector<cv::Point2f> inner = interior_region(o, p);
  const double behind = o.outline_distance_m * (1.0 + p.t2_ratio);
  std::vector<double> zi, through;
  for (const MonoPoint* s : candidates) {
    if (cv::pointPolygonTest(inner, s->pixel, false) < 0) continue;
    if (!outline || s->point.z <= behind)
      zi.push_back(s->point.z);
    else if (surrounded(s->pixel, *outline, o.bbox_px, image))
      through.push_back(s->point.z);
    else
      ++o.beside_points;
  }
  std::vector<double> far;  // coarse points seen through it
  for (const MonoPoint* s : coarse)
    if (outline && s->point.z > behind * (1.0 + s->depth_uncertainty) &&
        cv::pointPolygonTest(inner, s->pixel, false) >= 0 &&
        surrounded(s->pixel, *outline, o.bbox_px, image))
      far.push_back(s->point.z);
  if (int(far.size()) >= p.min_outline_points)
    through.insert(through.end(), far.begin(), far.end());
  if (o.beside_points > int(through.size()))
    o.beside_points += int(through.size());
  else
    zi.insert(zi.end(), through.begin(), through.end());
  o.interior_points = int(zi.size());
  if (zi.empty()) return;  // no evidence against a closed face
  o.interior_distance_m = median(zi);
  o.kind = kind_from_distances(o.outline_distance_m, *o.interior_distance_m, p);
}

// Silhouette obstacles: faces off the ground, touching faces at one depth joined.
std::vector<MonoObstacle> face_obstacles(const std::vector<SilhouetteFace>& faces_in,
                                         const cv::Vec4d& ground, const MonoParams& p) {
  std::vector<const SilhouetteFace*> faces;
  for (const auto& f : faces_in) {
    cv::Point3d mean(0, 0, 0);
    for (const auto& x : f.outline_m) mean += x;
    if (!f.outline_m.empty() && !on_ground(mean / double(f.outline_m.size()), ground, p))
      faces.push_back(&f);
  }
  const int gap = 2 * p.silhouette_band_px + 2;
  std::vector<cv::Rect> boxes;
  for (const auto* f : faces) {
    const cv::Rect b = cv::boundingRect(f->outline);
    boxes.emplace_back(b.x - gap, b.y - gap, b.width + 2 * gap, b.height + 2 * gap);
  }
  const std::vector<int> label = groups(faces.size(), [&](std::size_t i, std::size_t j) {
    return (boxes[i] & boxes[j]).area() > 0 &&
           similar_depth(faces[i]->depth_m, faces[j]->depth_m, p.cluster_depth_ratio);
  });
  std::vector<MonoObstacle> out;
  for (std::size_t root = 0; root < faces.size(); ++root) {
    std::vector<cv::Point2f> px;
    std::vector<cv::Point3d> pts;
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (label[i] == int(root)) {
        px.insert(px.end(), faces[i]->outline.begin(), faces[i]->outline.end());
        pts.insert(pts.end(), faces[i]->outline_m.begin(), faces[i]->outline_m.end());
      }
    MonoObstacle o;
    o.silhouette = true;
    if (!px.empty() && make_obstacle(px, pts, o)) out.push_back(std::move(o));
  }
  return out;
}

// Appends the coarse points' clusters to `pts` (the outline points, labelled by `label`): a
// cluster of at least 3 whose box lies within cluster_px of a cluster of `pts` of median depth
// within cluster_depth_ratio of its own touches the nearest such, and joins it when it has more
// points (an outline mostly near the epipole, its few ranged points on one edge); otherwise it
// is left out (the ranged outline stands as it is: the coarse points' noisier depths would
// only move its hull). The others get labels of their own. The coarse points cluster at half the
// link distance and with twice the core neighbours: their depths are noisier, and a trail of them
// between a far box and the wall behind it must not join the two (coarse_clusters: `cl`).
std::vector<int> coarse_clusters(const std::vector<MonoPoint>& coarse, const MonoParams& p) {
  return mono::clusters(coarse, 0.5 * p.cluster_px, p.cluster_depth_ratio,
                        2 * p.cluster_core_neighbours);
}

void attach_coarse(std::vector<MonoPoint>& pts, std::vector<int>& label,
                   const std::vector<MonoPoint>& coarse, const std::vector<int>& cl,
                   const MonoParams& p) {
  if (coarse.empty()) return;
  const Boxes good = cluster_boxes(pts, label), loose = cluster_boxes(coarse, cl);
  int next = label.empty() ? 0 : *std::max_element(label.begin(), label.end()) + 1;
  constexpr int kDrop = -1;
  std::vector<int> to(loose.roots.size(), kDrop);
  for (std::size_t c = 0; c < loose.roots.size(); ++c) {
    double best = 1e300;
    std::size_t touched = good.roots.size();
    for (std::size_t g = 0; g < good.roots.size() && loose.z[c].size() >= 3; ++g) {
      const double gap = box_gap(good, g, loose, c);
      if (gap <= p.cluster_px && gap < best &&
          similar_depth(median(good.z[g]), median(loose.z[c]), p.cluster_depth_ratio)) {
        best = gap;
        touched = g;
      }
    }
    if (touched == good.roots.size())
      to[c] = next++;
    else if (loose.z[c].size() > good.z[touched].size())
      to[c] = good.roots[touched];
  }
  for (std::size_t i = 0; i < coarse.size(); ++i)
    if (to[loose.index[i]] != kDrop) {
      pts.push_back(coarse[i]);
      label.push_back(to[loose.index[i]]);
    }
}

// Ground beside an obstacle's foot that joined its cluster: far ahead, a ground point whose
// depth is 10 % short of where its ray meets the plane is within the depth error of one pixel,
// yet beyond the ground tolerance, and a far box's foot is as near the plane. Of a cluster
// (`label`), the points less than kFootHeightM above the ground plane (n.X + d, d > 0) lie
// under its body (its points above that) or are ground: those outside the columns of its body
// (kFootSlackPx aside) are flagged. Nothing is flagged without a plane or in a cluster without
// a body (a low obstacle).
constexpr double kFootHeightM = 0.25;
constexpr float kFootSlackPx = 8;

std::vector<char> ground_beside_foot(const std::vector<MonoPoint>& pts,
                                     const std::vector<int>& label, const cv::Vec4d& g) {
  auto low = [&](const MonoPoint& m) {
    return g[3] > 0 && g[0] * m.point.x + g[1] * m.point.y + g[2] * m.point.z + g[3] < kFootHeightM;
  };
  const Boxes b = cluster_boxes(pts, label);
  std::vector<float> lo(b.roots.size(), 1e30f), hi(b.roots.size(), -1e30f);  // body columns
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!low(pts[i])) {
      lo[b.index[i]] = std::min(lo[b.index[i]], pts[i].pixel.x);
      hi[b.index[i]] = std::max(hi[b.index[i]], pts[i].pixel.x);
    }
  std::vector<char> flag(pts.size(), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int k = b.index[i];
    flag[i] = lo[k] <= hi[k] && low(pts[i]) &&
              (pts[i].pixel.x < lo[k] - kFootSlackPx || pts[i].pixel.x > hi[k] + kFootSlackPx);
  }
  return flag;
}

bool overlapping(const MonoObstacle& a, const MonoObstacle& b, double depth_ratio) {
  const cv::Rect2d inter = a.bbox_px & b.bbox_px;
  const double small = std::min(a.bbox_px.area(), b.bbox_px.area());
  return small > 0 && inter.area() >= 0.5 * small &&
         similar_depth(a.outline_distance_m, b.outline_distance_m, depth_ratio);
}

}  // namespace

PointOutlines merge_points(const std::vector<MonoPoint>& mops_in,
                           const std::vector<MonoPoint>& sift, const MonoParams& p, cv::Size image,
                           const std::vector<MonoPoint>& coarse) {
  PointOutlines m;
  // The MOPS points off the ground plane (fitted to the MOPS and SIFT points together).
  std::vector<const MonoPoint*> all;
  for (const auto& q : mops_in) all.push_back(&q);
  for (const auto& s : sift) all.push_back(&s);
  // Points on or below it are ground (nothing stands below the ground).
  cv::Vec4d& ground = m.ground;
  const std::vector<bool> on_plane = mono::ground_points(all, p, &ground);
  auto off_ground = [&](std::size_t i) {
    return !on_plane[i] && !on_ground(all[i]->point, ground, p);
  };
  std::vector<MonoPoint>& mops = m.outline_points;
  for (std::size_t i = 0; i < mops_in.size(); ++i)
    if (off_ground(i)) mops.push_back(mops_in[i]);
  // Interior evidence is off the ground too: ground seen through a frame's hole lies just
  // behind its sill, and ground an outline's hull spills over lies in front of the face.
  std::vector<const MonoPoint*> sift_off;
  for (std::size_t i = 0; i < sift.size(); ++i)
    if (off_ground(mops_in.size() + i)) {
      sift_off.push_back(&sift[i]);
      m.sift_off.push_back(i);
    }

  // The coarse points (near the epipole) off the ground: clusters of them join the outline they
  // touch at their depth, or stand alone (a far box ahead, whose points the motion barely moves).
  // Their clusters and the outline points' labels do not depend on each other: both at once.
  std::vector<MonoPoint> loose;
  for (const MonoPoint& c : coarse)
    if (!on_ground(c.point, ground, p)) loose.push_back(c);
  std::vector<int> label, loose_label;
  util::parallel_tasks(2, [&](int task) {
    if (task == 1) {
      loose_label = coarse_clusters(loose, p);
      return;
    }
    label = split_beside(
        mops,
        split_front(
            mops,
            attach_fragments(mops,
                             join_parts(mops,
                                        mono::clusters(mops, p.cluster_px, p.cluster_depth_ratio,
                                                       p.cluster_core_neighbours),
                                        p),
                             p),
            p),
        p);
  });
  const std::size_t n_good = mops.size();
  attach_coarse(mops, label, loose, loose_label, p);
  std::vector<int> roots = label;
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  std::vector<MonoObstacle>& out = m.obstacles;
  const std::vector<char> ground_spill = ground_beside_foot(mops, label, ground);
  for (int root : roots) {
    std::vector<cv::Point2f> px;
    std::vector<cv::Point3d> pts, near_epipole;
    std::vector<const MonoPoint*> others = sift_off, coarse_others;
    for (std::size_t i = 0; i < mops.size(); ++i)
      if (ground_spill[i]) {
        continue;
      } else if (label[i] == root) {
        px.push_back(mops[i].pixel);
        (i < n_good ? pts : near_epipole).push_back(mops[i].point);
      } else {
        (i < n_good ? others : coarse_others).push_back(&mops[i]);
      }
    // The outline's distance from its well-ranged points where it has enough of them.
    if (int(pts.size()) < p.min_outline_points)
      pts.insert(pts.end(), near_epipole.begin(), near_epipole.end());
    if (int(pts.size()) < p.min_outline_points) continue;
    MonoObstacle o;
    if (!make_obstacle(px, pts, o)) continue;
    o.near_epipole_points = int(near_epipole.size());
    classify(o, others, p, &px, image, coarse_others);
    out.push_back(std::move(o));
  }
  return m;
}

std::vector<MonoObstacle> merge_faces(PointOutlines m, const std::vector<MonoPoint>& sift,
                                      const std::vector<SilhouetteFace>& faces,
                                      const MonoParams& p) {
  std::vector<MonoObstacle>& out = m.obstacles;
  std::vector<const MonoPoint*> points;
  for (std::size_t i : m.sift_off) points.push_back(&sift[i]);
  for (const auto& q : m.outline_points) points.push_back(&q);
  for (MonoObstacle& f : face_obstacles(faces, m.ground, p)) {
    classify(f, points, p);
    // One obstacle where a MOPS outline and a silhouette cover one place at one depth.
    bool covered = false;
    for (auto it = out.begin(); it != out.end();) {
      if (!overlapping(*it, f, p.cluster_depth_ratio)) {
        ++it;
      } else if (it->bbox_px.area() >= f.bbox_px.area()) {
        covered = true;
        ++it;
      } else {
        it = out.erase(it);
      }
    }
    if (!covered) out.push_back(std::move(f));
  }
  std::sort(out.begin(), out.end(), [](const MonoObstacle& a, const MonoObstacle& b) {
    return a.outline_distance_m < b.outline_distance_m;
  });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].id = int(i) + 1;
  return out;
}

std::vector<MonoObstacle> merge_obstacles(const std::vector<MonoPoint>& mops,
                                          const std::vector<MonoPoint>& sift, const MonoParams& p,
                                          const std::vector<SilhouetteFace>& faces, cv::Size image,
                                          const std::vector<MonoPoint>& coarse, cv::Vec4d* ground) {
  PointOutlines m = merge_points(mops, sift, p, image, coarse);
  if (ground) *ground = m.ground;
  return merge_faces(std::move(m), sift, faces, p);
}

}  // namespace uav
