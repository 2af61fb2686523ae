// Flat faces and their depth by a plane sweep of their silhouette (see silhouettes.hpp).
#include "mono/silhouettes.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "fallback/simd_clones.hpp"
#include "mono/sweep_projection.hpp"

namespace uav::mono {

namespace {

constexpr double kMinDepth = 0.5, kMaxDepth = 40.0;
constexpr int kCoarseSteps = 120, kFineSteps = 24;
constexpr std::size_t kMaxSamples = 2500;
// The interior sweep's best depth beyond T1 of the outline's depth counts when it correlates
// this much better than every depth within T1 of it (a weakly textured frame before a smooth
// wall: 0.09-0.2 on seeds 7200-7219).
constexpr double kOutlineMargin = 0.08;
// Pieces of a boundary band swept on their own: the band's samples in square tiles of this
// side, and the fewest samples a tile needs to count.
constexpr int kTilePx = 48;
constexpr int kMinTileSamples = 30;
// Without a distinct depth for the whole band, the tiles with one at a common depth (within
// T1) carry the face when they hold this share of the band's samples.
constexpr double kMinTileSupport = 0.3;

// Samples [begin, end) of a band that lie in one tile.
struct TileRun {
  int tile, begin, end;
};

// Boundary band samples of one face: CUR pixels, their rays (normalised, z = 1) turned into
// PREV's axes, whether they are flat in CUR (1 or 0), and their tile (kTilePx squares of
// CUR, tiles of them). The samples are ordered by tile (the scores count them, so their order
// does not matter), `runs` the ranges of one tile.
struct Band {
  std::vector<cv::Point2f> px;
  TurnedRays ray;
  std::vector<uchar> flat;
  std::vector<int> tile;
  std::vector<TileRun> runs;
  int tiles = 0;
};

std::vector<cv::Point3d> rays_of(const std::vector<cv::Point2f>& px, const PinholeCamera& cam) {
  std::vector<cv::Point3d> rays;
  if (px.empty()) return rays;
  std::vector<cv::Point2f> norm;
  cv::undistortPoints(px, norm, cv::Mat(cam.K), cam.D.empty() ? cv::noArray() : cam.D);
  for (const auto& n : norm) rays.emplace_back(n.x, n.y, 1.0);
  return rays;
}

// PREV <- CUR camera motion and the intrinsics.
struct Motion {
  cv::Matx33d R;
  cv::Vec3d t;
  PinholeCamera cam;
};

Motion motion(const PinholeCamera& cam, const Eigen::Isometry3d& pose_prev,
              const Eigen::Isometry3d& pose_cur) {
  const Eigen::Isometry3d cur_to_prev = pose_prev.inverse() * pose_cur;
  Motion m;
  m.cam = cam;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.R(r, c) = cur_to_prev.linear()(r, c);
    m.t[r] = cur_to_prev.translation()[r];
  }
  return m;
}

Band boundary_band(const cv::Mat& labels, int label, const cv::Rect& bbox, const cv::Mat& flat,
                   const Motion& mo, int band) {
  const cv::Rect roi =
      (bbox + cv::Size(2 * band + 2, 2 * band + 2) - cv::Point(band + 1, band + 1)) &
      cv::Rect(0, 0, labels.cols, labels.rows);
  const cv::Mat face = labels(roi) == label;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * band + 1, 2 * band + 1});
  cv::Mat inner, outer;
  cv::erode(face, inner, k);
  cv::dilate(face, outer, k);
  const cv::Mat ring = outer - inner;  // inner and outer band together
  Band b;
  const int border = band;
  for (int y = 0; y < ring.rows; ++y)
    for (int x = 0; x < ring.cols; ++x) {
      if (!ring.at<uchar>(y, x)) continue;
      const int gx = x + roi.x, gy = y + roi.y;
      if (gx < border || gy < border || gx >= labels.cols - border || gy >= labels.rows - border)
        continue;
      b.px.emplace_back(float(gx), float(gy));
      b.flat.push_back(flat.at<uchar>(gy, gx) != 0);
    }
  if (b.px.size() > kMaxSamples) {  // every k-th sample
    const std::size_t step = (b.px.size() + kMaxSamples - 1) / kMaxSamples;
    std::size_t n = 0;
    for (std::size_t i = 0; i < b.px.size(); i += step, ++n) {
      b.px[n] = b.px[i];
      b.flat[n] = b.flat[i];
    }
    b.px.resize(n);
    b.flat.resize(n);
  }
  const int tile_cols = (labels.cols + kTilePx - 1) / kTilePx;
  b.tiles = tile_cols * ((labels.rows + kTilePx - 1) / kTilePx);
  std::vector<int> tile_of;
  for (const auto& q : b.px) tile_of.push_back(int(q.y) / kTilePx * tile_cols + int(q.x) / kTilePx);
  std::vector<int> order(b.px.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int u, int v) { return tile_of[std::size_t(u)] < tile_of[std::size_t(v)]; });
  std::vector<cv::Point2f> px(order.size());
  std::vector<uchar> flat_of(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t k = std::size_t(order[i]);
    px[i] = b.px[k];
    flat_of[i] = b.flat[k];
    b.tile.push_back(tile_of[k]);
    if (b.runs.empty() || b.runs.back().tile != b.tile.back())
      b.runs.push_back({b.tile.back(), int(i), int(i)});
    ++b.runs.back().end;
  }
  b.px = std::move(px);
  b.flat = std::move(flat_of);
  b.ray = turned_rays(rays_of(b.px, mo.cam), mo.R);
  return b;
}

// Share of `agree` among `valid` of `n` samples, -1 when fewer than half of them are valid.
double share(int agree, int valid, int n) {
  return 2 * valid < n || valid == 0 ? -1.0 : double(agree) / valid;
}

// Share of the band's samples, placed at depth z in CUR, whose flatness in PREV equals theirs
// in CUR (samples leaving PREV's image are not counted; -1 when fewer than half remain). With
// `by_tile`, adds each tile's agreeing and valid samples to (*by_tile)[2 tile], [2 tile + 1].
double sweep_score(const Band& b, double z, const Motion& m, const cv::Mat& prev_flat,
                   std::vector<int>& offset, std::vector<int>* by_tile = nullptr) {
  pixels_at_depth(b.ray, z, m.t, m.cam, prev_flat.size(), int(prev_flat.step), offset);
  const uchar* pf = prev_flat.data;
  int valid = 0, agree = 0;
  for (const TileRun& run : b.runs) {
    int a = 0, v = 0;
    for (int i = run.begin; i < run.end; ++i) {
      const int o = offset[std::size_t(i)];
      if (o < 0) continue;
      a += (pf[o] != 0) == (b.flat[std::size_t(i)] != 0);
      ++v;
    }
    agree += a;
    valid += v;
    if (by_tile) {
      (*by_tile)[2 * run.tile] += a;
      (*by_tile)[2 * run.tile + 1] += v;
    }
  }
  return share(agree, valid, int(offset.size()));
}

// The index of the best of `scores` when it is a distinct depth: not at either end of the
// sweep, at least p.silhouette_min_score, and p.silhouette_min_contrast above the median
// score; -1 otherwise.
int distinct_best(const std::vector<double>& scores, const MonoParams& p) {
  const int n = int(scores.size());
  const int best = int(std::max_element(scores.begin(), scores.end()) - scores.begin());
  if (best <= 0 || best >= n - 1 || scores[best] < p.silhouette_min_score) return -1;
  std::vector<double> sorted = scores;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  return scores[best] - sorted[n / 2] < p.silhouette_min_contrast ? -1 : best;
}

// A face's depth from the pieces of its boundary when the band as a whole has none (an edge
// along the epipolar lines or between two flat parts fits every depth, and a slanted face's
// edges lie at different depths: both dilute the band's peak). A tile speaks when its sweep
// varies (best score p.silhouette_min_contrast / 2 above its median); the step that the most
// samples of tiles with a distinct depth of their own (distinct_best) lie within p.t1_ratio of
// is the face's, when they hold at least kMinTileSupport of the speaking tiles' samples and a
// tenth of the band's; -1 otherwise. `agree_valid` holds each step's by_tile counts of
// sweep_score.
int tile_depth_step(const Band& b, const std::vector<std::vector<int>>& agree_valid, double ratio,
                    const MonoParams& p) {
  const int steps = int(agree_valid.size());
  std::vector<int> size(b.tiles, 0);
  for (int t : b.tile) ++size[t];
  std::vector<int> distinct(steps, 0);  // samples of the distinct tiles, by their best step
  int speaking = 0;
  std::vector<double> scores(steps);
  for (int t = 0; t < b.tiles; ++t) {
    if (size[t] < kMinTileSamples) continue;
    for (int k = 0; k < steps; ++k)
      scores[k] = share(agree_valid[k][2 * t], agree_valid[k][2 * t + 1], size[t]);
    std::vector<double> sorted = scores;
    std::nth_element(sorted.begin(), sorted.begin() + steps / 2, sorted.end());
    if (*std::max_element(scores.begin(), scores.end()) - sorted[steps / 2] <
        0.5 * p.silhouette_min_contrast)
      continue;
    speaking += size[t];
    const int best = distinct_best(scores, p);
    if (best >= 0) distinct[best] += size[t];
  }
  // Steps within T1 of a centre c: |k - c| log(ratio) <= log(1 + t1).
  const int span = int(std::log1p(p.t1_ratio) / std::log(ratio));
  int best_step = -1, best_support = 0;
  for (int c = 0; c < steps; ++c) {
    int support = 0;
    for (int k = std::max(0, c - span); k <= std::min(steps - 1, c + span); ++k)
      support += distinct[k];
    if (support > best_support) {
      best_support = support;
      best_step = c;
    }
  }
  const bool enough = best_support >= kMinTileSupport * speaking &&
                      10 * best_support >= int(b.px.size()) && best_support > 0;
  return enough ? best_step : -1;
}

float bilinear(const cv::Mat& m, cv::Point2f q) {
  const int x0 = int(std::floor(q.x)), y0 = int(std::floor(q.y));
  const float fx = q.x - float(x0), fy = q.y - float(y0);
  auto at = [&](int x, int y) { return float(m.at<uchar>(y, x)); };
  const float top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
  const float bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
  return top + fy * (bottom - top);
}

// Whether part `label` of `labels` (its box `bbox`) encloses a hole of at least `min_area` px:
// a frame's thin flat bars around the background seen through it.
bool encloses_hole(const cv::Mat& labels, int label, const cv::Rect& bbox, int min_area) {
  if (double(bbox.area()) < 2.0 * min_area) return false;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> tree;
  cv::findContours(labels(bbox) == label, contours, tree, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  for (std::size_t i = 0; i < contours.size(); ++i)
    if (tree[i][3] >= 0 && cv::contourArea(contours[i]) >= min_area) return true;
  return false;
}

// Appends the faces of CUR's flat mask (its parts of at least p.flat_min_area_px pixels, or of
// at least half that around a hole of p.flat_min_area_px, whose band sweep into PREV's flat mask
// finds a distinct depth).
void faces_of_masks(const cv::Mat& prev_flat, const cv::Mat& cur_flat, const Motion& mo,
                    const MonoParams& p, std::vector<SilhouetteFace>& out, cv::Mat& labels) {
  const PinholeCamera& cam = mo.cam;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(cur_flat, labels, stats, centroids, 8, CV_32S);
  for (int label = 1; label < n; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    const cv::Rect bbox(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    if (area < p.flat_min_area_px &&
        !(2 * area >= p.flat_min_area_px && encloses_hole(labels, label, bbox, p.flat_min_area_px)))
      continue;
    const Band b = boundary_band(labels, label, bbox, cur_flat, mo, p.silhouette_band_px);
    if (b.px.size() < 20) continue;
    std::vector<double> scores(kCoarseSteps);
    std::vector<std::vector<int>> by_tile(kCoarseSteps, std::vector<int>(2 * b.tiles, 0));
    std::vector<int> offset;
    const double ratio = std::pow(kMaxDepth / kMinDepth, 1.0 / (kCoarseSteps - 1));
    for (int k = 0; k < kCoarseSteps; ++k)
      scores[k] =
          sweep_score(b, kMinDepth * std::pow(ratio, k), mo, prev_flat, offset, &by_tile[k]);
    int best = distinct_best(scores, p);
    if (best < 0) best = tile_depth_step(b, by_tile, ratio, p);
    if (best < 0) continue;
    double z = kMinDepth * std::pow(ratio, best), score = scores[best];
    for (int k = 0; k <= kFineSteps; ++k) {
      const double zk = kMinDepth * std::pow(ratio, best - 1 + 2.0 * k / kFineSteps);
      const double s = sweep_score(b, zk, mo, prev_flat, offset);
      if (s > score) {
        score = s;
        z = zk;
      }
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(labels(bbox) == label, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE,
                     bbox.tl());
    std::vector<cv::Point> all;
    for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
    std::vector<cv::Point> hull;
    cv::convexHull(all, hull);
    SilhouetteFace f;
    f.depth_m = z;
    f.score = score;
    f.area_px = stats.at<int>(label, cv::CC_STAT_AREA);
    f.outline.assign(hull.begin(), hull.end());
    for (const auto& r : rays_of(f.outline, cam)) f.outline_m.push_back(r * z);
    out.push_back(std::move(f));
  }
}

// One row of flat_gradient: |Sobel_x| + |Sobel_y| (3x3) of rows a (above), b, c (below), w
// columns; sum and diff hold w + 2 ints. Integer sums, exact in float: the values of cv::Sobel's
// CV_32F images.
UAV_SIMD_CLONES void gradient_row(const uchar* a, const uchar* b, const uchar* c, int w, int* sum,
                                  int* diff, float* out) {
  for (int x = 0; x < w; ++x) {
    sum[x + 1] = int(a[x]) + 2 * int(b[x]) + int(c[x]);
    diff[x + 1] = int(c[x]) - int(a[x]);
  }
  sum[0] = sum[1];
  diff[0] = diff[1];
  sum[w + 1] = sum[w];
  diff[w + 1] = diff[w];
  for (int x = 0; x < w; ++x) {
    const int gx = sum[x + 2] - sum[x];
    const int gy = diff[x] + 2 * diff[x + 1] + diff[x + 2];
    out[x] = float(std::abs(gx) + std::abs(gy));
  }
}

}  // namespace

void flat_gradient(const cv::Mat& grey, cv::Mat& out) {
  CV_Assert(grey.type() == CV_8UC1);
  out.create(grey.size(), CV_32F);
  const int w = grey.cols, h = grey.rows;
  // Per row: the columns' vertical sums (1 2 1) and differences (-1 0 1) of the rows above and
  // below (border replicate), each with one replicated column on either side.
  std::vector<int> sum(std::size_t(w) + 2), diff(std::size_t(w) + 2);
  for (int y = 0; y < h; ++y)
    gradient_row(grey.ptr<uchar>(std::max(y - 1, 0)), grey.ptr<uchar>(y),
                 grey.ptr<uchar>(std::min(y + 1, h - 1)), w, sum.data(), diff.data(),
                 out.ptr<float>(y));
}

cv::Mat flat_gradient(const cv::Mat& grey) {
  cv::Mat out;
  flat_gradient(grey, out);
  return out;
}

void flat_mask_of_gradient(const cv::Mat& gradient, int radius, const MonoParams& p, cv::Mat& mean,
                           cv::Mat& mask) {
  const int side = 2 * radius + 1;
  cv::boxFilter(gradient, mean, -1, {side, side}, {-1, -1}, true, cv::BORDER_REPLICATE);
  cv::compare(mean, p.flat_max_gradient, mask, cv::CMP_LT);
}

cv::Mat flat_mask_of_gradient(const cv::Mat& gradient, int radius, const MonoParams& p) {
  cv::Mat mean, mask;
  flat_mask_of_gradient(gradient, radius, p, mean, mask);
  return mask;
}

cv::Mat flat_mask(const cv::Mat& grey, int radius, const MonoParams& p) {
  return flat_mask_of_gradient(flat_gradient(grey), radius, p);
}

std::vector<SilhouetteFace> flat_faces_of_gradients(const cv::Mat& prev_gradient,
                                                    const cv::Mat& cur_gradient,
                                                    const PinholeCamera& cam,
                                                    const Eigen::Isometry3d& pose_prev,
                                                    const Eigen::Isometry3d& pose_cur, int radius,
                                                    const MonoParams& p, FlatScratch& s) {
  std::vector<SilhouetteFace> out;
  flat_mask_of_gradient(prev_gradient, radius, p, s.mean, s.prev_mask);
  flat_mask_of_gradient(cur_gradient, radius, p, s.mean, s.cur_mask);
  faces_of_masks(s.prev_mask, s.cur_mask, motion(cam, pose_prev, pose_cur), p, out, s.labels);
  return out;
}

std::vector<SilhouetteFace> flat_faces_of_radius(const cv::Mat& prev, const cv::Mat& cur,
                                                 const PinholeCamera& cam,
                                                 const Eigen::Isometry3d& pose_prev,
                                                 const Eigen::Isometry3d& pose_cur, int radius,
                                                 const MonoParams& p) {
  FlatScratch scratch;
  return flat_faces_of_gradients(flat_gradient(prev), flat_gradient(cur), cam, pose_prev, pose_cur,
                                 radius, p, scratch);
}

}  // namespace uav::mono

namespace uav::mono {

int interior_steps() {
  return kCoarseSteps;
}

std::optional<InteriorSweep> interior_samples(const cv::Mat& cur, const PinholeCamera& cam,
                                              const Eigen::Isometry3d& pose_prev,
                                              const Eigen::Isometry3d& pose_cur,
                                              const std::vector<cv::Point2f>& region,
                                              double outline_depth_m, const MonoParams& p,
                                              const cv::Vec4d& ground) {
  const cv::Rect box = cv::boundingRect(region) & cv::Rect(1, 1, cur.cols - 2, cur.rows - 2);
  if (box.area() <= 0) return std::nullopt;
  const int step = std::max(2, int(std::sqrt(double(box.area()) / double(kMaxSamples))));
  std::vector<cv::Point2f> px;
  InteriorSweep s;
  std::vector<float>& c = s.grey;
  // Where the ray of (x, y) meets the ground lies within T2 behind DM, or in front of it.
  const bool use_ground = ground[3] > 0 && outline_depth_m > 0;
  const double fx = cam.K(0, 0), fy = cam.K(1, 1), cx = cam.K(0, 2), cy = cam.K(1, 2);
  const double ground_limit = outline_depth_m * (1.0 + p.t2_ratio);
  auto near_ground = [&](int x, int y) {
    const double nr = ground[0] * (x - cx) / fx + ground[1] * (y - cy) / fy + ground[2];
    return nr < 0 && -ground[3] / nr <= ground_limit;
  };
  for (int y = box.y; y < box.br().y; y += step)
    for (int x = box.x; x < box.br().x; x += step)
      if (cv::pointPolygonTest(region, cv::Point2f(float(x), float(y)), false) >= 0 &&
          !(use_ground && near_ground(x, y))) {
        px.emplace_back(float(x), float(y));
        c.push_back(float(cur.at<uchar>(y, x)));
      }
  if (px.size() < 50) return std::nullopt;
  double mean = 0, var = 0;
  for (float v : c) mean += v;
  mean /= double(c.size());
  for (float v : c) var += (v - mean) * (v - mean);
  if (std::sqrt(var / double(c.size())) < p.interior_min_sd) return std::nullopt;  // flat
  const Motion mo = motion(cam, pose_prev, pose_cur);
  s.rays = turned_rays(rays_of(px, cam), mo.R);
  s.t = mo.t;
  s.cam = mo.cam;
  return s;
}

double interior_score(const InteriorSweep& s, const cv::Mat& prev, int k, std::vector<float>& qx,
                      std::vector<float>& qy) {
  const double ratio = std::pow(kMaxDepth / kMinDepth, 1.0 / (kCoarseSteps - 1));
  project_at_depth(s.rays, kMinDepth * std::pow(ratio, k), s.t, s.cam, qx, qy);
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int n = 0;
  for (std::size_t i = 0; i < qx.size(); ++i) {
    if (!(qx[i] >= 0 && qy[i] >= 0 && qx[i] < prev.cols - 1 && qy[i] < prev.rows - 1)) continue;
    const double a = s.grey[i], b = bilinear(prev, {qx[i], qy[i]});
    sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
    ++n;
  }
  if (10 * n < 7 * int(qx.size())) return -1.0;  // most of the region leaves PREV
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : -1.0;
}

std::optional<InteriorDepth> interior_pick(const std::vector<double>& scores,
                                           double outline_depth_m, const MonoParams& p) {
  const double ratio = std::pow(kMaxDepth / kMinDepth, 1.0 / (kCoarseSteps - 1));
  int best = 0;
  for (int k = 0; k < kCoarseSteps; ++k)
    if (scores[k] > scores[best]) best = k;
  if (scores[best] < p.interior_min_zncc) return std::nullopt;
  std::vector<double> sorted = scores;
  std::nth_element(sorted.begin(), sorted.begin() + kCoarseSteps / 2, sorted.end());
  const double best_z = kMinDepth * std::pow(ratio, best);
  if (scores[best] - sorted[kCoarseSteps / 2] >= p.silhouette_min_contrast)
    return InteriorDepth{best_z, scores[best]};
  // A smooth background's correlation peaks broadly, and with log-spaced depths the median
  // falls among the far ones: what the rule needs is only that the interior is not at the
  // outline's depth, i.e. that the best depth lies beyond T1 of DM and correlates better
  // than every depth within T1 of DM (which would call the face closed).
  if (!(outline_depth_m > 0) || std::abs(best_z - outline_depth_m) <= p.t1_ratio * outline_depth_m)
    return std::nullopt;
  double at_outline = -1;
  for (int k = 0; k < kCoarseSteps; ++k) {
    const double z = kMinDepth * std::pow(ratio, k);
    if (std::abs(z - outline_depth_m) <= p.t1_ratio * outline_depth_m)
      at_outline = std::max(at_outline, scores[k]);
  }
  if (at_outline < -0.5 || scores[best] - at_outline < kOutlineMargin) return std::nullopt;
  return InteriorDepth{best_z, scores[best]};
}

std::optional<InteriorDepth> interior_depth(const cv::Mat& prev, const cv::Mat& cur,
                                            const PinholeCamera& cam,
                                            const Eigen::Isometry3d& pose_prev,
                                            const Eigen::Isometry3d& pose_cur,
                                            const std::vector<cv::Point2f>& region,
                                            double outline_depth_m, const MonoParams& p,
                                            const cv::Vec4d& ground) {
  const std::optional<InteriorSweep> s =
      interior_samples(cur, cam, pose_prev, pose_cur, region, outline_depth_m, p, ground);
  if (!s) return std::nullopt;
  std::vector<double> scores(kCoarseSteps);
  std::vector<float> qx, qy;
  for (int k = 0; k < kCoarseSteps; ++k) scores[k] = interior_score(*s, prev, k, qx, qy);
  return interior_pick(scores, outline_depth_m, p);
}

}  // namespace uav::mono
