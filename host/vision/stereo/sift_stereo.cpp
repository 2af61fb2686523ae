// SIFT support points on a rectified pair, sparse disparity discs, piecewise-planar hole fill.
#include "stereo/sift_stereo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "stereo/disparity_plane.hpp"
#include "uav/box_filter.hpp"
#include "uav/match.hpp"
#include "uav/match_select.hpp"

namespace uav::stereo {

namespace {

std::vector<cv::Point2f> positions(const Features& f) {
  std::vector<cv::Point2f> p;
  p.reserve(f.keypoints.size());
  for (const auto& k : f.keypoints) p.emplace_back(k.x, k.y);
  return p;
}

using Plane = DisparityPlane;

PlaneSample sample_of(const SupportPoint& q) {
  return {q.x, q.y, q.disparity};
}

// Least-squares plane through the points; a constant plane when they are (nearly) collinear.
Plane fit_plane(const std::vector<SupportPoint>& pts, const std::vector<int>& idx) {
  return least_squares_plane(
      idx, [&](int i) { return sample_of(pts[i]); }, false);
}

std::vector<int> inliers_of(const Plane& pl, const std::vector<SupportPoint>& pts,
                            const std::vector<int>& idx, float tol) {
  std::vector<int> in;
  for (int i : idx)
    if (std::abs(pl.at(pts[i].x, pts[i].y) - pts[i].disparity) <= tol) in.push_back(i);
  return in;
}

// Dominant plane of the points: the constant plane of each point and planes of pseudo-random
// triples (fixed seed: deterministic) are scored by inlier count, the best refitted.
std::vector<int> dominant_plane(const std::vector<SupportPoint>& pts, const std::vector<int>& idx,
                                float tol, Plane& best) {
  std::vector<int> best_in;
  auto consider = [&](const Plane& pl) {
    std::vector<int> in = inliers_of(pl, pts, idx, tol);
    if (in.size() > best_in.size()) {
      best_in = std::move(in);
      best = pl;
    }
  };
  plane_hypotheses(
      idx.size(), 96, 0x9e3779b9u, 4.0, [&](std::size_t k) { return sample_of(pts[idx[k]]); },
      consider);
  for (int round = 0; round < 2 && best_in.size() >= 3; ++round) {
    best = fit_plane(pts, best_in);
    best_in = inliers_of(best, pts, idx, tol);
  }
  return best_in;
}

// Binary dilation (CV_8UC1 0 / 255) by a (2 r + 1)^2 square, separably with running counts
// (pixels outside the image count as 0).
cv::Mat square_dilate(const cv::Mat& m, int r) {
  const int w = m.cols, h = m.rows;
  cv::Mat rows(m.size(), CV_32SC1), out(m.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const uchar* s = m.ptr<uchar>(y);
    int* o = rows.ptr<int>(y);
    int count = 0;
    for (int x = 0; x < std::min(r, w); ++x) count += s[x] != 0;
    for (int x = 0; x < w; ++x) {
      if (x + r < w) count += s[x + r] != 0;
      if (x - r - 1 >= 0) count -= s[x - r - 1] != 0;
      o[x] = count;
    }
  }
  for (int x = 0; x < w; ++x) {
    int count = 0;
    for (int y = 0; y < std::min(r, h); ++y) count += rows.at<int>(y, x) > 0;
    for (int y = 0; y < h; ++y) {
      if (y + r < h) count += rows.at<int>(y + r, x) > 0;
      if (y - r - 1 >= 0) count -= rows.at<int>(y - r - 1, x) > 0;
      out.at<uchar>(y, x) = count > 0 ? 255 : 0;
    }
  }
  return out;
}

}  // namespace

std::vector<SupportPoint> sift_support_points(Runtime& rt, const cv::Mat& left,
                                              const cv::Mat& right, int min_disparity,
                                              int num_disparities, const SiftParams& sp,
                                              float ratio) {
  const Features fl = detect_sift(rt, left, sp);
  const Features fr = detect_sift(rt, right, sp);
  std::vector<SupportPoint> out;
  if (fl.keypoints.empty() || fr.keypoints.empty()) return out;
  EpipolarFilter ep;
  ep.F = cv::Matx33f(0, 0, 0, 0, 0, -1, 0, 1, 0);
  ep.query_points = positions(fl);
  ep.train_points = positions(fr);
  ep.max_distance_px = 1.0f;
  MatchParams mp;
  mp.epipolar = &ep;
  std::vector<KnnMatch> knn;
  match_descriptors(rt, fl.descriptors, fr.descriptors, knn, mp);
  for (const Match& m : ratio_test(knn, ratio)) {
    const Keypoint& a = fl.keypoints[m.query];
    const Keypoint& b = fr.keypoints[m.train];
    const float d = a.x - b.x;
    if (!(d > float(min_disparity)) || d > float(min_disparity + num_disparities)) continue;
    out.push_back({a.x, a.y, d, a.size});
  }
  return out;
}

cv::Mat sparse_disparity16(const std::vector<SupportPoint>& pts, cv::Size size, short invalid,
                           float min_radius_px) {
  cv::Mat disp(size, CV_16SC1, cv::Scalar(invalid));
  // Far points first so nearer (larger disparity) discs are drawn over them.
  std::vector<SupportPoint> order = pts;
  std::sort(order.begin(), order.end(),
            [](const SupportPoint& a, const SupportPoint& b) { return a.disparity < b.disparity; });
  for (const auto& p : order) {
    const int r = int(std::lround(std::max(min_radius_px, p.size * 0.5f)));
    cv::circle(disp, cv::Point(int(std::lround(p.x)), int(std::lround(p.y))), r,
               cv::Scalar(std::lround(p.disparity * 16.0f)), cv::FILLED, cv::LINE_8);
  }
  return disp;
}

cv::Mat low_texture_mask(Runtime& rt, const cv::Mat& grey, int ksize, int threshold) {
  cv::Mat g(grey.size(), CV_8UC1);
  const int w = grey.cols, h = grey.rows;
  for (int y = 0; y < h; ++y) {
    const uchar* up = grey.ptr<uchar>(std::max(y - 1, 0));
    const uchar* dn = grey.ptr<uchar>(std::min(y + 1, h - 1));
    const uchar* c = grey.ptr<uchar>(y);
    uchar* o = g.ptr<uchar>(y);
    auto at = [&](int x, int xl, int xr) {
      const int gx = std::abs(int(c[xr]) - int(c[xl]));
      const int gy = std::abs(int(dn[x]) - int(up[x]));
      o[x] = uchar(std::min(255, gx + gy));
    };
    at(0, 0, std::min(1, w - 1));
    for (int x = 1; x < w - 1; ++x) at(x, x - 1, x + 1);  // the interior: no clamps, vectors
    if (w > 1) at(w - 1, w - 2, w - 1);
  }
  cv::Mat mean;
  BoxFilterParams bp;
  bp.ksize = ksize;
  box_filter(rt, g, mean, bp);
  return mean < threshold;
}

int fill_holes_from_support(cv::Mat& disparity16, const cv::Mat& unreliable,
                            const std::vector<SupportPoint>& pts, int min_disparity,
                            int num_disparities, int margin_px, float max_residual_px,
                            double min_inlier_fraction) {
  if (pts.empty()) return 0;
  cv::Mat holes = disparity16 < min_disparity * 16;
  if (!unreliable.empty()) holes |= unreliable;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(holes, labels, stats, centroids, 8, CV_32S);
  const cv::Rect frame(0, 0, disparity16.cols, disparity16.rows);
  const double lo = min_disparity, hi = min_disparity + num_disparities;
  int filled = 0;
  for (int lab = 1; lab < n; ++lab) {
    const cv::Rect box(stats.at<int>(lab, cv::CC_STAT_LEFT), stats.at<int>(lab, cv::CC_STAT_TOP),
                       stats.at<int>(lab, cv::CC_STAT_WIDTH),
                       stats.at<int>(lab, cv::CC_STAT_HEIGHT));
    const cv::Rect grown = cv::Rect(box.x - margin_px, box.y - margin_px, box.width + 2 * margin_px,
                                    box.height + 2 * margin_px) &
                           frame;
    // Support: the SIFT points around the region and the valid SAD pixels of its rim (the
    // ring 1..margin px outside it), every second rim pixel.
    std::vector<SupportPoint> sup;
    for (const auto& q : pts)
      if (grown.contains(cv::Point(int(q.x), int(q.y)))) sup.push_back(q);
    const cv::Mat inside = labels(grown) == lab;
    const cv::Mat rim = square_dilate(inside, margin_px) & ~inside;
    for (int y = 0; y < grown.height; y += 2) {
      const uchar* m = rim.ptr<uchar>(y);
      const short* d = disparity16.ptr<short>(grown.y + y);
      const uchar* u = unreliable.empty() ? nullptr : unreliable.ptr<uchar>(grown.y + y);
      for (int x = y % 4 / 2; x < grown.width; x += 2)
        if (m[x] && d[grown.x + x] >= min_disparity * 16 && !(u && u[grown.x + x]))
          sup.push_back({float(grown.x + x), float(grown.y + y), d[grown.x + x] / 16.0f, 1.0f});
    }
    std::vector<int> idx(sup.size());
    for (std::size_t i = 0; i < sup.size(); ++i) idx[i] = int(i);
    if (idx.size() < 3) continue;
    Plane pl;
    const std::vector<int> in = dominant_plane(sup, idx, max_residual_px, pl);
    if (in.size() < 3 || double(in.size()) < min_inlier_fraction * double(idx.size())) continue;
    // The hull is drawn into the region's box only (coordinates relative to it).
    std::vector<cv::Point> cloud, hull;
    for (int i : in)
      cloud.emplace_back(int(std::lround(sup[i].x)) - box.x, int(std::lround(sup[i].y)) - box.y);
    cv::convexHull(cloud, hull);
    cv::Mat area = cv::Mat::zeros(box.size(), CV_8UC1);
    cv::fillConvexPoly(area, hull, cv::Scalar(255));
    cv::polylines(area, hull, true, cv::Scalar(255), 2 * margin_px + 1);
    for (int y = box.y; y < box.y + box.height; ++y) {
      const int* l = labels.ptr<int>(y);
      const uchar* a = area.ptr<uchar>(y - box.y);
      short* d = disparity16.ptr<short>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (l[x] != lab || !a[x - box.x]) continue;
        filled += set_plane_disparity(d[x], pl, x, y, lo, hi);
      }
    }
  }
  return filled;
}

}  // namespace uav::stereo
