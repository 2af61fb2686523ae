// Synthetic obstacle courses: geometry, depth rendering and reference shortest paths.
#include "support/synthetic_course.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>

namespace uav::testkit {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

double seg_point_distance(cv::Point2d a, cv::Point2d b, cv::Point2d p) {
  const cv::Point2d d = b - a;
  const double len2 = d.dot(d);
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return cv::norm(a + d * t - p);
}

/// Narrows [t0, t1] to the parameters where o + t d lies inside [lo, hi] in each of `dims`
/// axes (Kay-Kajiya slabs); empty (t0 > t1) when the line misses the box.
void clip_to_slabs(int dims, const double* o, const double* d, const double* lo, const double* hi,
                   double& t0, double& t1) {
  for (int k = 0; k < dims; ++k) {
    if (d[k] == 0) {
      if (o[k] < lo[k] || o[k] > hi[k]) t0 = kInf;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
}

double box_point_distance(const Box& b, cv::Point2d p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  return std::hypot(dx, dy);
}

/// Distance between segment p-q and a box footprint: 0 when the segment enters it (clipped
/// against the slabs), else the least of the ends to the box and the corners to the segment.
double segment_box_distance(const Box& b, cv::Point2d p, cv::Point2d q) {
  double t0 = 0, t1 = 1;
  const double o[2] = {p.x, p.y}, d[2] = {q.x - p.x, q.y - p.y};
  const double lo[2] = {b.min.x, b.min.y}, hi[2] = {b.max.x, b.max.y};
  clip_to_slabs(2, o, d, lo, hi, t0, t1);
  if (t0 <= t1) return 0;
  double best = std::min(box_point_distance(b, p), box_point_distance(b, q));
  for (const cv::Point2d& c :
       {b.min, b.max, cv::Point2d(b.min.x, b.max.y), cv::Point2d(b.max.x, b.min.y)})
    best = std::min(best, seg_point_distance(p, q, c));
  return best;
}

}  // namespace

double Course::footprint_distance(cv::Point2d p) const {
  double best = kInf;
  for (const Cylinder& c : cylinders)
    best = std::min(best, std::max(0.0, cv::norm(p - c.centre) - c.radius));
  for (const Box& b : boxes) best = std::min(best, box_point_distance(b, p));
  return best;
}

double Course::polyline_distance(const std::vector<cv::Vec3d>& pts, double step) const {
  double best = kInf;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const cv::Point2d a(pts[k][0], pts[k][1]);
    best = std::min(best, footprint_distance(a));
    if (k + 1 == pts.size()) break;
    const cv::Point2d b(pts[k + 1][0], pts[k + 1][1]);
    const int n = std::max(1, static_cast<int>(std::ceil(cv::norm(b - a) / step)));
    for (int i = 1; i < n; ++i)
      best = std::min(best, footprint_distance(a + (b - a) * (double(i) / n)));
  }
  return best;
}

Eigen::Isometry3d look_pose(const cv::Vec3d& position, double yaw, double pitch) {
  const Eigen::Vector3d f(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch),
                          -std::sin(pitch));
  const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0);
  const Eigen::Vector3d down = f.cross(right);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = right;
  t.linear().col(1) = down;
  t.linear().col(2) = f;
  t.translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  return t;
}

Eigen::Isometry3d look_at(const cv::Vec3d& position, const cv::Vec3d& target) {
  const cv::Vec3d d = target - position;
  return look_pose(position, std::atan2(d[1], d[0]), std::atan2(-d[2], std::hypot(d[0], d[1])));
}

std::vector<cv::Vec3f> render_points(const Course& course, const Eigen::Isometry3d& pose,
                                     const RenderCamera& cam) {
  std::vector<cv::Vec3f> out;
  const Eigen::Matrix3d r = pose.linear();
  const Eigen::Vector3d o = pose.translation();
  for (int v = 0; v < cam.height; v += cam.step) {
    for (int u = 0; u < cam.width; u += cam.step) {
      const Eigen::Vector3d dc((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const Eigen::Vector3d d = r * dc;  // world direction; parameter t = camera depth
      double best = kInf;
      if (d.z() < 0) best = -o.z() / d.z();
      for (const Cylinder& c : course.cylinders) {
        const double ox = o.x() - c.centre.x, oy = o.y() - c.centre.y;
        const double a = d.x() * d.x() + d.y() * d.y();
        const double b = 2 * (ox * d.x() + oy * d.y());
        const double cc = ox * ox + oy * oy - c.radius * c.radius;
        const double disc = b * b - 4 * a * cc;
        if (a > 0 && disc >= 0) {
          const double t = (-b - std::sqrt(disc)) / (2 * a);
          const double z = o.z() + t * d.z();
          if (t > 0 && t < best && z >= 0 && z <= c.height) best = t;
        }
        if (d.z() != 0) {
          const double t = (c.height - o.z()) / d.z();
          const double x = ox + t * d.x(), y = oy + t * d.y();
          if (t > 0 && t < best && x * x + y * y <= c.radius * c.radius) best = t;
        }
      }
      for (const Box& bx : course.boxes) {
        const double lo[3] = {bx.min.x, bx.min.y, bx.z_min}, hi[3] = {bx.max.x, bx.max.y, bx.z_max};
        double t0 = -kInf, t1 = kInf;
        clip_to_slabs(3, o.data(), d.data(), lo, hi, t0, t1);
        if (t0 <= t1 && t0 > 0 && t0 < best) best = t0;
      }
      if (best < kInf && best * dc.norm() <= cam.max_range_m)
        out.emplace_back(float(best * dc.x()), float(best * dc.y()), float(best));
    }
  }
  return out;
}

double shortest_path_around_cylinders(const Course& course, cv::Point2d a, cv::Point2d b,
                                      double clearance, int samples) {
  Course only;
  only.cylinders = course.cylinders;
  return shortest_path_with_clearance(only, a, b, clearance, samples);
}

double shortest_path_with_clearance(const Course& course, cv::Point2d a, cv::Point2d b,
                                    double clearance, int samples) {
  // Nodes on circumscribed polygons of the inflated circles and of the inflated boxes' corner
  // arcs: chords between them stay outside the inflated obstacles.
  std::vector<cv::Point2d> nodes{a, b};
  const double rr = clearance / std::cos(kPi / samples);
  auto free_point = [&](cv::Point2d p) {
    for (const Cylinder& c : course.cylinders)
      if (cv::norm(p - c.centre) < c.radius + clearance - 1e-9) return false;
    for (const Box& x : course.boxes)
      if (box_point_distance(x, p) < clearance - 1e-9) return false;
    return true;
  };
  auto ring = [&](cv::Point2d centre, double radius, int from, int to) {
    for (int i = from; i <= to; ++i) {
      const double ang = 2 * kPi * i / samples;
      const cv::Point2d p = centre + cv::Point2d(std::cos(ang), std::sin(ang)) * radius;
      if (free_point(p)) nodes.push_back(p);
    }
  };
  for (const Cylinder& c : course.cylinders)
    ring(c.centre, (c.radius + clearance) / std::cos(kPi / samples), 0, samples - 1);
  const int q = samples / 4;
  for (const Box& x : course.boxes) {
    ring({x.max.x, x.max.y}, rr, 0, q);
    ring({x.min.x, x.max.y}, rr, q, 2 * q);
    ring({x.min.x, x.min.y}, rr, 2 * q, 3 * q);
    ring({x.max.x, x.min.y}, rr, 3 * q, samples);
  }
  auto visible = [&](cv::Point2d p, cv::Point2d q2) {
    for (const Cylinder& c : course.cylinders)
      if (seg_point_distance(p, q2, c.centre) < c.radius + clearance - 1e-9) return false;
    for (const Box& x : course.boxes)
      if (segment_box_distance(x, p, q2) < clearance - 1e-9) return false;
    return true;
  };
  const std::size_t n = nodes.size();
  std::vector<double> dist(n, kInf);
  std::vector<bool> done(n, false);
  dist[0] = 0;
  for (std::size_t it = 0; it < n; ++it) {
    std::size_t u = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && dist[i] < kInf && (u == n || dist[i] < dist[u])) u = i;
    if (u == n) break;
    if (u == 1) return dist[1];
    done[u] = true;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      const double w = dist[u] + cv::norm(nodes[u] - nodes[v]);
      if (w < dist[v] && visible(nodes[u], nodes[v])) dist[v] = w;
    }
  }
  return -1;
}

double shortest_path_around_convex(const std::vector<cv::Point2d>& polygon, cv::Point2d a,
                                   cv::Point2d b) {
  std::vector<cv::Point2f> pts;
  for (const cv::Point2d& p : polygon) pts.emplace_back(float(p.x), float(p.y));
  const int ia = static_cast<int>(pts.size());
  pts.emplace_back(float(a.x), float(a.y));
  pts.emplace_back(float(b.x), float(b.y));
  std::vector<int> hull;
  cv::convexHull(pts, hull, false, false);
  const auto pa = std::find(hull.begin(), hull.end(), ia),
             pb = std::find(hull.begin(), hull.end(), ia + 1);
  if (pa == hull.end() || pb == hull.end()) return -1;
  const int m = static_cast<int>(hull.size());
  auto walk = [&](int from, int to, int dir) {
    double len = 0;
    for (int i = from; i != to; i = (i + dir + m) % m) {
      const int j = (i + dir + m) % m;
      len += cv::norm(pts[hull[i]] - pts[hull[j]]);
    }
    return len;
  };
  const int ka = static_cast<int>(pa - hull.begin()), kb = static_cast<int>(pb - hull.begin());
  return std::min(walk(ka, kb, 1), walk(ka, kb, -1));
}

std::vector<cv::Point2d> inflated_box(const Box& b, double r, int per_corner) {
  const cv::Point2d corners[4] = {
      {b.max.x, b.max.y}, {b.min.x, b.max.y}, {b.min.x, b.min.y}, {b.max.x, b.min.y}};
  std::vector<cv::Point2d> out;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i <= per_corner; ++i) {
      const double ang = kPi / 2 * (k + double(i) / per_corner);
      out.push_back(corners[k] + cv::Point2d(std::cos(ang), std::sin(ang)) * r);
    }
  return out;
}

}  // namespace uav::testkit
