// FlightSequence: a seeded obstacle course along a weaving path (boxes and poles beside it,
// open frames across it) and the camera poses along the path; frames rendered on demand.
#include <cmath>
#include <random>

#include "uav/error.hpp"
#include "uav/synth.hpp"

namespace uav::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

double path_slope(const CourseOptions& c, double z) {
  return c.weave_amplitude * 2 * kPi / c.weave_period * std::sin(2 * kPi * z / c.weave_period);
}

void validate(const CourseOptions& c) {
  if (c.frames < 1 || c.frames > 10000000)
    throw Error(ErrorCode::InvalidArgument, "FlightSequence: frames must be 1..10000000");
  if (!(c.fps > 0) || !(c.speed > 0) || !(c.camera_height > 0.6) || !(c.weave_period > 0) ||
      !(c.weave_amplitude >= 0) || !(c.obstacle_spacing >= 1.5) || !(c.clearance > 0))
    throw Error(ErrorCode::InvalidArgument,
                "FlightSequence: need fps, speed, weave_period, clearance > 0, camera_height > "
                "0.6 m, weave_amplitude >= 0 and obstacle_spacing >= 1.5 m");
}

/// A course's random draws and its scene: obstacles get their id, texture and albedo on add.
struct Builder {
  Builder(unsigned seed, const CourseOptions& c) : rng(seed), options(c) {
    scene.seed = seed;
    scene.ground_y = c.camera_height;
  }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  void add(Obstacle o) {
    o.id = int(scene.obstacles.size());
    o.textured = uniform(0, 1) >= options.low_texture_fraction;
    o.albedo = uniform(0.3, 0.75);
    o.texture_seed = scene.seed * 97u + unsigned(o.id) * 7919u + 13u;
    scene.obstacles.push_back(o);
  }
  std::mt19937 rng;
  const CourseOptions& options;
  SynthScene scene;
};

SynthScene build_course(unsigned seed, const CourseOptions& c) {
  Builder b(seed, c);
  SynthScene& scene = b.scene;
  auto uniform = [&b](double lo, double hi) { return b.uniform(lo, hi); };
  const double length = c.speed * (c.frames - 1) / c.fps;
  scene.wall_z = length + 12;
  const double h = c.camera_height;
  auto add = [&b](Obstacle o) { b.add(o); };
  for (double z = 3.0; z < length + 6.0; z += c.obstacle_spacing) {
    const double px = course_path_x(c, z);
    if (uniform(0, 1) < c.frame_fraction) {
      Obstacle f;
      f.kind = ObstacleKind::Frame;
      f.bar = uniform(0.1, 0.16);
      f.width = 2 * f.bar + uniform(1.6, 2.4);
      f.sill = uniform(0.15, std::max(0.16, h - 0.5 - f.bar));
      f.height = h + 0.45 + f.bar + uniform(0.1, 0.6);
      f.depth = uniform(0.12, 0.2);
      f.yaw = std::atan(path_slope(c, z));
      f.base = Eigen::Vector3d(px, h, z);
      add(f);
      continue;
    }
    for (int side = -1; side <= 1; side += 2) {
      if (uniform(0, 1) < 0.3) continue;
      Obstacle o;
      if (uniform(0, 1) < 0.55) {
        o.kind = ObstacleKind::Box;
        o.width = uniform(0.3, 1.4);
        o.depth = uniform(0.3, std::min(1.0, c.obstacle_spacing - 1.0));
        o.height = uniform(0.5, 2.4);
        o.yaw = uniform(-0.4, 0.4);
      } else {
        o.kind = ObstacleKind::Pole;
        o.width = o.depth = 2 * uniform(0.05, 0.15);
        o.height = uniform(1.8, 3.5);
      }
      const double r = 0.5 * std::hypot(o.width, o.depth);
      const double drift = std::fabs(c.weave_amplitude * 2 * kPi / c.weave_period) * r;
      const double offset = c.clearance + r + drift + uniform(0.0, 1.5);
      const double oz = z + uniform(-0.3, 0.3);
      o.base = Eigen::Vector3d(course_path_x(c, oz) + side * offset, h, oz);
      add(o);
    }
  }
  return std::move(scene);
}

/// The GapRow course (see CourseLayout); `goal` gets the point 1.5 m past the post.
SynthScene build_gap_row(unsigned seed, const CourseOptions& c, Eigen::Vector3d& goal) {
  Builder b(seed, c);
  SynthScene& scene = b.scene;
  auto uniform = [&b](double lo, double hi) { return b.uniform(lo, hi); };
  const double h = c.camera_height, length = c.speed * (c.frames - 1) / c.fps;
  const double front = length + 2.0;
  const double gap_x = uniform(-0.8, 0.8), gap_w = uniform(1.5, 1.95);
  double row_back = front;
  auto add = [&b](Obstacle o) { b.add(o); };
  // Boxes side by side from each gap edge outwards to |x| = 4.5.
  for (int side = -1; side <= 1; side += 2) {
    double edge = gap_x + side * 0.5 * gap_w;
    while (side * edge < 4.5) {
      Obstacle o;
      o.kind = ObstacleKind::Box;
      o.width = uniform(0.6, 1.5);
      o.depth = uniform(0.3, 0.6);
      o.height = uniform(1.6, 2.6);
      o.base = Eigen::Vector3d(edge + side * 0.5 * o.width, h, front + 0.5 * o.depth);
      row_back = std::max(row_back, front + o.depth);
      edge += side * o.width;
      add(o);
    }
  }
  Obstacle post;
  post.kind = ObstacleKind::Pole;
  post.width = post.depth = uniform(0.2, 0.3);
  post.height = 2.5;
  const double post_side = uniform(0, 1) < 0.5 ? -1 : 1;
  const double post_z = row_back + uniform(1.0, 1.6) + 0.5 * post.depth;
  post.base = Eigen::Vector3d(gap_x + post_side * uniform(0.3, 0.7), h, post_z);
  add(post);
  scene.wall_z = post_z + 12;
  goal = Eigen::Vector3d(gap_x, 0, post_z + 0.5 * post.depth + 1.5);
  return std::move(scene);
}

}  // namespace

double course_path_x(const CourseOptions& c, double z) {
  return c.weave_amplitude * (1 - std::cos(2 * kPi * z / c.weave_period));
}

FlightSequence::FlightSequence(unsigned seed, const SynthCamera& camera,
                               const CourseOptions& course, const RenderOptions& options)
    : camera_(camera), course_(course), options_(options) {
  validate(course);
  if (course_.layout == CourseLayout::GapRow) {
    course_.weave_amplitude = 0;  // straight towards the row
    scene_ = build_gap_row(seed, course_, goal_);
  } else {
    scene_ = build_course(seed, course_);
    const double end = course_.speed * (course_.frames - 1) / course_.fps;
    goal_ = Eigen::Vector3d(course_path_x(course_, end), 0, end);
  }
  camera_.pose = Eigen::Isometry3d::Identity();
}

std::int64_t FlightSequence::timestamp_ns(int index) const {
  return course_.start_ns + std::int64_t(std::llround(double(index) * 1e9 / course_.fps));
}

Pose FlightSequence::pose(int index) const {
  if (index < 0 || index >= size())
    throw Error(ErrorCode::InvalidArgument, "FlightSequence: frame index " + std::to_string(index) +
                                                " outside 0.." + std::to_string(size() - 1));
  const double z = course_.speed * index / course_.fps;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan(path_slope(course_, z)), Eigen::Vector3d::UnitY())
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(course_path_x(course_, z), 0, z);
  const std::int64_t ns = timestamp_ns(index);
  return to_pose(double(ns / 1000000000) + double(ns % 1000000000) * 1e-9, T);
}

std::vector<Pose> FlightSequence::poses() const {
  std::vector<Pose> out;
  out.reserve(std::size_t(size()));
  for (int i = 0; i < size(); ++i) out.push_back(pose(i));
  return out;
}

SynthFrame FlightSequence::frame(int index) const {
  SynthFrame f;
  f.index = index;
  f.pose = pose(index);
  f.timestamp_ns = timestamp_ns(index);
  SynthCamera cam = camera_;
  cam.pose = to_isometry(f.pose);
  RenderOptions o = options_;
  o.noise_seed = options_.noise_seed + unsigned(index) * 2u;
  f.stereo = render_stereo(scene_, cam, o);
  return f;
}

SynthView FlightSequence::view(int index) const {
  RenderOptions o = options_;
  o.noise_seed = options_.noise_seed + unsigned(index) * 2u;
  return render_view(scene_, camera_, to_isometry(pose(index)), o);
}

}  // namespace uav::synth
