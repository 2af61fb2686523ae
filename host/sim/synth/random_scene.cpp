// random_scene: seeded placement of boxes, poles and open frames in front of the camera,
// without overlaps, some side by side at different depths; the variations of unseen scenes
// (texture scale, hanging boxes, touching boxes, near obstacles) from a second generator.
#include <algorithm>
#include <cmath>
#include <random>

#include "uav/error.hpp"
#include "uav/synth.hpp"

namespace uav::synth {

namespace {

struct Sampler {
  std::mt19937 rng;
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  bool chance(double p) { return uniform(0, 1) < p; }
};

// Radius of the circle around an obstacle's footprint (any yaw).
double footprint_radius(const Obstacle& o) {
  return 0.5 * std::hypot(o.width, o.depth);
}

Obstacle random_shape(Sampler& s) {
  Obstacle o;
  const double k = s.uniform(0, 1);
  if (k < 0.45) {
    o.kind = ObstacleKind::Box;
    o.width = s.uniform(0.3, 1.6);
    o.height = s.uniform(0.4, 2.2);
    o.depth = s.uniform(0.3, 1.4);
    o.yaw = s.uniform(-0.5, 0.5);
  } else if (k < 0.75) {
    o.kind = ObstacleKind::Pole;
    o.width = o.depth = 2 * s.uniform(0.05, 0.15);
    o.height = s.uniform(1.8, 3.5);
  } else {
    o.kind = ObstacleKind::Frame;
    o.width = s.uniform(1.4, 2.4);
    o.bar = s.uniform(0.1, 0.2);
    o.sill = s.uniform(0.2, 0.6);
    o.height = std::max(s.uniform(1.6, 2.6), o.sill + 2 * o.bar + 0.8);
    o.depth = s.uniform(0.12, 0.25);
    o.yaw = s.uniform(-0.25, 0.25);
  }
  return o;
}

bool clear_of(const std::vector<Obstacle>& placed, const Obstacle& o, const Obstacle* except) {
  for (const Obstacle& q : placed) {
    if (&q == except) continue;
    const double gap = std::hypot(q.base.x() - o.base.x(), q.base.z() - o.base.z());
    if (gap < footprint_radius(q) + footprint_radius(o) + 0.05) return false;
  }
  return true;
}

// True when the obstacle's centre is inside the horizontal field of view.
bool in_view(const Obstacle& o, double tan_fov) {
  return std::fabs(o.base.x()) <= o.base.z() * tan_fov;
}

double texture_scale(Sampler& v, const SceneOptions& opt) {
  if (opt.texture_scale_min == opt.texture_scale_max) return opt.texture_scale_min;
  return std::exp(v.uniform(std::log(opt.texture_scale_min), std::log(opt.texture_scale_max)));
}

// A box touching the side of box `a` (same yaw, side faces in contact), its front face within
// +-touching_depth_ratio of a's front depth; false when it would leave the view or collide.
bool touching_box(Sampler& v, const SceneOptions& opt, const std::vector<Obstacle>& placed,
                  const Obstacle& a, double tan_fov, Obstacle& b) {
  b = Obstacle();
  b.kind = ObstacleKind::Box;
  b.yaw = a.yaw;
  b.width = v.uniform(0.3, 1.2);
  b.height = v.uniform(0.5, 2.0);
  b.depth = v.uniform(0.3, 1.0);
  const double a_front = a.base.z() - a.depth / 2;
  const double dz = v.uniform(-opt.touching_depth_ratio, opt.touching_depth_ratio) * a_front;
  const double side = v.chance(0.5) ? 1 : -1;
  // b's centre in a's frame: beside a along x, its front face dz behind a's.
  const Eigen::Vector3d local(side * (a.width + b.width) / 2, 0, (b.depth - a.depth) / 2 + dz);
  b.base = obstacle_to_world(a) * local;
  b.base.y() = a.base.y();
  b.textured = a.textured;
  b.albedo = v.uniform(0.3, 0.75);
  return in_view(b, tan_fov) && b.base.z() - b.depth / 2 > 0.3 && clear_of(placed, b, &a);
}

void validate(const SceneOptions& opt) {
  if (opt.min_obstacles < 0 || opt.max_obstacles < opt.min_obstacles || opt.max_obstacles > 64)
    throw Error(ErrorCode::InvalidArgument,
                "random_scene: need 0 <= min_obstacles <= max_obstacles <= 64");
  if (!(opt.min_distance > 0) || !(opt.max_distance >= opt.min_distance) ||
      !(opt.wall_distance > opt.max_distance + 1))
    throw Error(ErrorCode::InvalidArgument,
                "random_scene: need 0 < min_distance <= max_distance < wall_distance - 1");
  if (!(opt.camera_height > 0) || !(opt.half_fov_x > 0 && opt.half_fov_x < 1.5))
    throw Error(ErrorCode::InvalidArgument,
                "random_scene: camera_height must be > 0 and half_fov_x in (0, 1.5)");
  if (!(opt.texture_scale_min > 0) || !(opt.texture_scale_max >= opt.texture_scale_min) ||
      !std::isfinite(opt.texture_scale_max) || !(opt.background_texture_scale > 0) ||
      !std::isfinite(opt.background_texture_scale))
    throw Error(ErrorCode::InvalidArgument,
                "random_scene: need 0 < texture_scale_min <= texture_scale_max and "
                "background_texture_scale > 0");
  for (double f : {opt.hanging_fraction, opt.touching_fraction, opt.near_fraction})
    if (!(f >= 0 && f <= 1))
      throw Error(ErrorCode::InvalidArgument,
                  "random_scene: hanging_, touching_ and near_fraction must be in [0, 1]");
  if (!(opt.hanging_min_m >= 0) || !(opt.hanging_max_m >= opt.hanging_min_m) ||
      !(opt.hanging_max_height_m >= 0.3))
    throw Error(ErrorCode::InvalidArgument,
                "random_scene: need 0 <= hanging_min_m <= hanging_max_m and "
                "hanging_max_height_m >= 0.3");
  if (!(opt.touching_depth_ratio >= 0 && opt.touching_depth_ratio < 0.5))
    throw Error(ErrorCode::InvalidArgument,
                "random_scene: touching_depth_ratio must be in [0, 0.5)");
  if (!(opt.near_min_distance > 0) || !(opt.near_max_distance >= opt.near_min_distance) ||
      !(opt.wall_distance > opt.near_max_distance + 1))
    throw Error(
        ErrorCode::InvalidArgument,
        "random_scene: need 0 < near_min_distance <= near_max_distance < wall_distance - 1");
}

}  // namespace

SynthScene random_scene(unsigned seed, const SceneOptions& opt) {
  validate(opt);
  Sampler s{std::mt19937(seed)};
  Sampler var{std::mt19937(seed ^ 0x9E3779B9u)};  // the variations' draws
  SynthScene scene;
  scene.seed = seed;
  scene.ground_y = opt.camera_height;
  scene.wall_z = opt.wall_distance;
  scene.textured_ground = scene.textured_wall = opt.textured_background;
  scene.background_texture_scale = opt.background_texture_scale;
  const int count = std::uniform_int_distribution<int>(opt.min_obstacles, opt.max_obstacles)(s.rng);
  const double tan_fov = std::tan(opt.half_fov_x);
  for (int i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      Obstacle o = random_shape(s);
      double front = s.uniform(opt.min_distance, opt.max_distance);
      double x = 0;
      const bool beside = !scene.obstacles.empty() && s.chance(opt.side_by_side_fraction);
      if (beside) {
        const Obstacle& p = scene.obstacles.back();
        const double p_front = p.base.z() - p.depth / 2;
        front = std::clamp(p_front + (s.chance(0.5) ? 1 : -1) * s.uniform(0.6, 2.5),
                           opt.min_distance, opt.max_distance);
        const double side = s.chance(0.5) ? 1 : -1;
        x = p.base.x() + side * (footprint_radius(p) + footprint_radius(o) + s.uniform(0.05, 0.5));
      } else {
        if (var.chance(opt.near_fraction))
          front = var.uniform(opt.near_min_distance, opt.near_max_distance);
        const double half_span = (front + o.depth / 2) * tan_fov * 0.85;
        x = s.uniform(-half_span, half_span);
      }
      double elevation = 0;
      if (o.kind == ObstacleKind::Box && var.chance(opt.hanging_fraction)) {
        elevation = var.uniform(opt.hanging_min_m, opt.hanging_max_m);
        o.height = std::min(o.height, var.uniform(0.3, opt.hanging_max_height_m));
      }
      o.base = Eigen::Vector3d(x, opt.camera_height - elevation, front + o.depth / 2);
      if (!in_view(o, tan_fov)) continue;
      if (!clear_of(scene.obstacles, o, nullptr)) continue;
      o.id = int(scene.obstacles.size());
      o.textured = !s.chance(opt.low_texture_fraction);
      o.albedo = s.uniform(0.3, 0.75);
      o.texture_seed = seed * 97u + unsigned(o.id) * 7919u + 13u;
      o.texture_scale = texture_scale(var, opt);
      scene.obstacles.push_back(o);
      Obstacle b;
      if (o.kind == ObstacleKind::Box && var.chance(opt.touching_fraction) &&
          touching_box(var, opt, scene.obstacles, scene.obstacles.back(), tan_fov, b) &&
          scene.obstacles.size() < 64) {
        b.id = int(scene.obstacles.size());
        b.texture_seed = seed * 97u + unsigned(b.id) * 7919u + 13u;
        b.texture_scale = texture_scale(var, opt);
        scene.obstacles.push_back(b);
      }
      break;
    }
  }
  return scene;
}

}  // namespace uav::synth
