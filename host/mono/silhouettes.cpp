// Flat faces and their depth by a plane sweep of their silhouette (see silhouettes.hpp).
#include "mono/silhouettes.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace uav::mono {

namespace {

constexpr double kMinDepth = 0.5, kMaxDepth = 40.0;
constexpr int kCoarseSteps = 120, kFineSteps = 24;
constexpr std::size_t kMaxSamples = 2500;

// Boundary band samples of one face: CUR pixels, their rays (normalised, z = 1) and whether
// they are flat in CUR.
struct Band {
  std::vector<cv::Point2f> px;
  std::vector<cv::Point3d> ray;
  std::vector<bool> flat;
};

Band boundary_band(const cv::Mat& labels, int label, const cv::Rect& bbox, const cv::Mat& flat,
                   const PinholeCamera& cam, int band) {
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
  if (b.px.empty()) return b;
  std::vector<cv::Point2f> norm;
  cv::undistortPoints(b.px, norm, cv::Mat(cam.K), cam.D.empty() ? cv::noArray() : cam.D);
  for (const auto& n : norm) b.ray.emplace_back(n.x, n.y, 1.0);
  return b;
}

// Share of the band's samples, placed at depth z in CUR, whose flatness in PREV equals theirs
// in CUR (samples leaving PREV's image are not counted; -1 when fewer than half remain).
double sweep_score(const Band& b, double z, const cv::Matx33d& R, const cv::Vec3d& t,
                   const PinholeCamera& cam, const cv::Mat& prev_flat) {
  std::vector<cv::Point3d> X(b.ray.size());
  for (std::size_t i = 0; i < X.size(); ++i) {
    const cv::Vec3d p = R * (cv::Vec3d(b.ray[i].x, b.ray[i].y, 1.0) * z) + t;
    X[i] = {p[0], p[1], p[2]};
  }
  std::vector<cv::Point2f> q(X.size());
  if (cam.D.empty()) {
    for (std::size_t i = 0; i < X.size(); ++i) {
      if (X[i].z < 0.05) {
        q[i] = {-1, -1};
        continue;
      }
      q[i] = {float(cam.K(0, 0) * X[i].x / X[i].z + cam.K(0, 2)),
              float(cam.K(1, 1) * X[i].y / X[i].z + cam.K(1, 2))};
    }
  } else {
    cv::projectPoints(X, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K), cam.D, q);
    for (std::size_t i = 0; i < X.size(); ++i)
      if (X[i].z < 0.05) q[i] = {-1, -1};
  }
  int valid = 0, agree = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const int x = int(std::lround(q[i].x)), y = int(std::lround(q[i].y));
    if (x < 0 || y < 0 || x >= prev_flat.cols || y >= prev_flat.rows) continue;
    ++valid;
    agree += (prev_flat.at<uchar>(y, x) != 0) == b.flat[i];
  }
  return 2 * valid < int(q.size()) ? -1.0 : double(agree) / valid;
}

}  // namespace

cv::Mat flat_mask(const cv::Mat& grey, const MonoParams& p) {
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Mat g = cv::abs(gx) + cv::abs(gy);
  const int side = 2 * p.flat_radius + 1;
  cv::boxFilter(g, g, -1, {side, side}, {-1, -1}, true, cv::BORDER_REPLICATE);
  return g < p.flat_max_gradient;
}

std::vector<SilhouetteFace> flat_faces(const cv::Mat& prev, const cv::Mat& cur,
                                       const PinholeCamera& cam, const Eigen::Isometry3d& pose_prev,
                                       const Eigen::Isometry3d& pose_cur, const MonoParams& p) {
  std::vector<SilhouetteFace> out;
  const cv::Mat cur_flat = flat_mask(cur, p), prev_flat = flat_mask(prev, p);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(cur_flat, labels, stats, centroids, 8, CV_32S);
  const Eigen::Isometry3d cur_to_prev = pose_prev.inverse() * pose_cur;
  cv::Matx33d R;
  cv::Vec3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = cur_to_prev.linear()(r, c);
    t[r] = cur_to_prev.translation()[r];
  }
  for (int label = 1; label < n; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < p.flat_min_area_px) continue;
    const cv::Rect bbox(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    const Band b = boundary_band(labels, label, bbox, cur_flat, cam, p.silhouette_band_px);
    if (b.px.size() < 20) continue;
    std::vector<double> scores(kCoarseSteps);
    const double ratio = std::pow(kMaxDepth / kMinDepth, 1.0 / (kCoarseSteps - 1));
    int best = -1;
    for (int k = 0; k < kCoarseSteps; ++k) {
      scores[k] = sweep_score(b, kMinDepth * std::pow(ratio, k), R, t, cam, prev_flat);
      if (best < 0 || scores[k] > scores[best]) best = k;
    }
    if (best <= 0 || best >= kCoarseSteps - 1 || scores[best] < p.silhouette_min_score) continue;
    std::vector<double> sorted = scores;
    std::nth_element(sorted.begin(), sorted.begin() + kCoarseSteps / 2, sorted.end());
    const double contrast = scores[best] - sorted[kCoarseSteps / 2];
    if (contrast < p.silhouette_min_contrast) continue;
    double z = kMinDepth * std::pow(ratio, best), score = scores[best];
    for (int k = 0; k <= kFineSteps; ++k) {
      const double zk = kMinDepth * std::pow(ratio, best - 1 + 2.0 * k / kFineSteps);
      const double s = sweep_score(b, zk, R, t, cam, prev_flat);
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
    std::vector<cv::Point2f> hp(hull.begin(), hull.end()), norm;
    cv::undistortPoints(hp, norm, cv::Mat(cam.K), cam.D.empty() ? cv::noArray() : cam.D);
    for (std::size_t i = 0; i < hp.size(); ++i) {
      f.outline.push_back(hp[i]);
      f.outline_m.emplace_back(norm[i].x * z, norm[i].y * z, z);
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace uav::mono
