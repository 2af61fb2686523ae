// Ray casting: analytic ray-plane, ray-box (slabs in the box frame) and ray-cylinder tests,
// each obstacle first culled by its world bounding box.
#include "synth/tracer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uav::synth::detail {

namespace {

constexpr double kEps = 1e-9;

// Entry parameter of the ray into the axis-aligned box [lo, hi], or +inf when it misses
// (or the box lies entirely behind the origin or beyond t_max).
double slab_entry(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
                  const Eigen::Vector3d& d, double t_max, int* axis) {
  double t0 = 0, t1 = t_max;
  int entry_axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double inv = 1.0 / d[i];
    double ta = (lo[i] - o[i]) * inv, tb = (hi[i] - o[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      entry_axis = i;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  if (axis) *axis = entry_axis;
  return entry_axis < 0 ? std::numeric_limits<double>::infinity() : t0;
}

// True when the ray meets the box [lo, hi] somewhere in (0, t_max) (origin inside included).
bool overlaps(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
              const Eigen::Vector3d& d, double t_max) {
  double t0 = 0, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double ta = (lo[i] - o[i]) * inv, tb = (hi[i] - o[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::vector<LocalBox> obstacle_boxes(const Obstacle& o) {
  const double w = o.width, h = o.height, d = o.depth, b = o.bar;
  switch (o.kind) {
    case ObstacleKind::Box:
      return {{{0, -h / 2, 0}, {w / 2, h / 2, d / 2}}};
    case ObstacleKind::Frame: {
      const double inner = w / 2 - b;
      return {{{-(w / 2 - b / 2), -h / 2, 0}, {b / 2, h / 2, d / 2}},
              {{w / 2 - b / 2, -h / 2, 0}, {b / 2, h / 2, d / 2}},
              {{0, -(h - b / 2), 0}, {inner, b / 2, d / 2}},
              {{0, -(o.sill + b / 2), 0}, {inner, b / 2, d / 2}}};
    }
    case ObstacleKind::Pole:
      break;
  }
  return {};
}

SceneTracer::SceneTracer(const SynthScene& scene) : scene_(scene) {
  for (const Obstacle& o : scene.obstacles) {
    Group g;
    g.label = o.id;
    g.seed = o.texture_seed;
    g.textured = o.textured;
    g.albedo = o.albedo;
    g.texture_scale = o.texture_scale;
    const Eigen::Isometry3d T = obstacle_to_world(o);
    if (o.kind == ObstacleKind::Pole) {
      g.cylinder = true;
      g.cx = o.base.x();
      g.cz = o.base.z();
      g.radius = o.width / 2;
      g.y_bottom = o.base.y();
      g.y_top = g.y_bottom - o.height;
      g.lo = Eigen::Vector3d(g.cx - g.radius, g.y_top, g.cz - g.radius);
      g.hi = Eigen::Vector3d(g.cx + g.radius, g.y_bottom, g.cz + g.radius);
    } else {
      g.first_box = int(boxes_.size());
      g.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      g.hi = -g.lo;
      for (const LocalBox& lb : obstacle_boxes(o)) {
        Box b{T.linear(), T * lb.centre, lb.half, lb.centre};
        boxes_.push_back(b);
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d corner(c & 1 ? lb.half.x() : -lb.half.x(),
                                       c & 2 ? lb.half.y() : -lb.half.y(),
                                       c & 4 ? lb.half.z() : -lb.half.z());
          const Eigen::Vector3d p = T * (lb.centre + corner);
          g.lo = g.lo.cwiseMin(p);
          g.hi = g.hi.cwiseMax(p);
        }
      }
      g.boxes = int(boxes_.size()) - g.first_box;
    }
    groups_.push_back(g);
  }
}

bool SceneTracer::hit_box(const Box& b, const Group& g, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& d, SurfaceHit& hit) const {
  const Eigen::Vector3d ol = b.R.transpose() * (o - b.centre);
  const Eigen::Vector3d dl = b.R.transpose() * d;
  int axis = -1;
  const double t = slab_entry(-b.half, b.half, ol, dl, hit.t, &axis);
  if (!(t < hit.t) || t <= kEps) return false;
  const Eigen::Vector3d p = ol + t * dl + b.offset;  // obstacle frame
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis] = dl[axis] > 0 ? -1 : 1;
  hit.t = t;
  hit.label = g.label;
  hit.normal = b.R * n;
  hit.u = axis == 0 ? p.z() : p.x();
  hit.v = axis == 1 ? p.z() : p.y();
  hit.seed = g.seed * 8u + unsigned(axis * 2 + (n[axis] > 0));
  hit.textured = g.textured;
  hit.albedo = g.albedo;
  hit.texture_scale = g.texture_scale;
  return true;
}

bool SceneTracer::hit_cylinder(const Group& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                               SurfaceHit& hit) const {
  const double ox = o.x() - g.cx, oz = o.z() - g.cz;
  bool found = false;
  const double a = d.x() * d.x() + d.z() * d.z();
  if (a > 1e-15) {
    const double b = 2 * (d.x() * ox + d.z() * oz);
    const double c = ox * ox + oz * oz - g.radius * g.radius;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double y = o.y() + t * d.y();
      if (t > kEps && t < hit.t && y >= g.y_top && y <= g.y_bottom) {
        const double px = ox + t * d.x(), pz = oz + t * d.z();
        hit.t = t;
        hit.normal = Eigen::Vector3d(px, 0, pz) / g.radius;
        hit.u = g.radius * std::atan2(px, -pz);
        hit.v = y;
        hit.seed = g.seed * 8u;
        found = true;
      }
    }
  }
  // The caps: the top seen from above, the bottom (of a hanging pole) seen from below.
  const bool from_above = d.y() > 1e-15 && o.y() < g.y_top;
  const bool from_below = d.y() < -1e-15 && o.y() > g.y_bottom;
  if (from_above || from_below) {
    const double t = ((from_above ? g.y_top : g.y_bottom) - o.y()) / d.y();
    const double px = ox + t * d.x(), pz = oz + t * d.z();
    if (t > kEps && t < hit.t && px * px + pz * pz <= g.radius * g.radius) {
      hit.t = t;
      hit.normal = Eigen::Vector3d(0, from_above ? -1 : 1, 0);
      hit.u = px;
      hit.v = pz;
      hit.seed = g.seed * 8u + (from_above ? 1u : 2u);
      found = true;
    }
  }
  if (found) {
    hit.label = g.label;
    hit.textured = g.textured;
    hit.albedo = g.albedo;
    hit.texture_scale = g.texture_scale;
  }
  return found;
}

bool SceneTracer::trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SurfaceHit& hit) const {
  hit = SurfaceHit();
  hit.t = std::numeric_limits<double>::infinity();
  if (d.y() > 0) {
    const double t = (scene_.ground_y - o.y()) / d.y();
    if (t > kEps) {
      const Eigen::Vector3d p = o + t * d;
      hit.t = t;
      hit.label = kLabelGround;
      hit.normal = Eigen::Vector3d(0, -1, 0);
      hit.u = p.x();
      hit.v = p.z();
      hit.seed = scene_.seed * 8u + 6u;
      hit.textured = scene_.textured_ground;
      hit.albedo = scene_.ground_albedo;
      hit.texture_scale = scene_.background_texture_scale;
    }
  }
  if (d.z() > 0) {
    const double t = (scene_.wall_z - o.z()) / d.z();
    if (t > kEps && t < hit.t) {
      const Eigen::Vector3d p = o + t * d;
      hit.t = t;
      hit.label = kLabelWall;
      hit.normal = Eigen::Vector3d(0, 0, -1);
      hit.u = p.x();
      hit.v = p.y();
      hit.seed = scene_.seed * 8u + 7u;
      hit.textured = scene_.textured_wall;
      hit.albedo = scene_.wall_albedo;
      hit.texture_scale = scene_.background_texture_scale;
    }
  }
  for (const Group& g : groups_) {
    if (!overlaps(g.lo, g.hi, o, d, hit.t)) continue;
    if (g.cylinder) {
      hit_cylinder(g, o, d, hit);
    } else {
      for (int i = 0; i < g.boxes; ++i) hit_box(boxes_[std::size_t(g.first_box + i)], g, o, d, hit);
    }
  }
  return hit.label != kLabelSky;
}

}  // namespace uav::synth::detail
