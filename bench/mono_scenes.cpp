// The rendered pairs of the monocular evaluation (see mono_scenes.hpp).
#include "mono_scenes.hpp"

#include <random>

#include "scene_sets.hpp"
#include "uav/poses.hpp"

namespace uav::bench {

namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

synth::SynthScene mono_scene(unsigned seed, std::string* shape, bool* frame_near,
                             bool* frame_textured, bool* box_textured) {
  std::mt19937 rng(seed * 7919u + 17u);
  synth::SynthScene s;
  s.seed = seed;
  s.background_texture_scale = uniform(rng, 1, 2);
  const double side = seed % 2 ? -1 : 1;  // the near box's lane: left (-1) or right

  synth::Obstacle box;
  box.kind = synth::ObstacleKind::Box;
  box.width = uniform(rng, 0.7, 1.3);
  box.height = uniform(rng, 1.0, 2.0);
  box.depth = uniform(rng, 0.4, 1.0);
  box.yaw = uniform(rng, -0.3, 0.3);
  const double box_front = uniform(rng, 2.0, 3.0);
  box.base = {side * uniform(rng, 0.9, 1.3), s.ground_y, box_front + box.depth / 2};
  box.textured = (seed / 2) % 2 == 1;
  box.texture_scale = std::exp(uniform(rng, std::log(12.0), std::log(24.0)));
  box.albedo = uniform(rng, 0.3, 0.75);
  box.texture_seed = seed * 31u + 1u;

  synth::Obstacle frame;
  frame.kind = synth::ObstacleKind::Frame;
  const int k = int(seed % 3);
  static const char* kShapes[] = {"square", "tall", "wide"};
  const double widths[] = {1.8, 1.3, 2.6}, heights[] = {1.8, 2.4, 1.5};
  frame.width = widths[k] * uniform(rng, 0.9, 1.1);
  frame.height = heights[k] * uniform(rng, 0.9, 1.1);
  frame.bar = uniform(rng, 0.12, 0.2);
  frame.sill = uniform(rng, 0.2, 0.4);
  frame.depth = uniform(rng, 0.12, 0.25);
  frame.yaw = uniform(rng, -0.2, 0.2);
  const bool near = (seed / 3) % 2 == 0;
  const double frame_front = near ? uniform(rng, 3.5, 4.5) : uniform(rng, 5.5, 7.0);
  frame.base = {-side * (0.3 + frame.width / 2 + uniform(rng, 0, 0.3)), s.ground_y,
                frame_front + frame.depth / 2};
  frame.textured = (seed / 4) % 2 == 0;
  frame.albedo = uniform(rng, 0.3, 0.75);
  frame.texture_seed = seed * 31u + 2u;

  synth::Obstacle far;
  far.kind = seed % 5 < 3 ? synth::ObstacleKind::Box : synth::ObstacleKind::Pole;
  far.width = far.kind == synth::ObstacleKind::Box ? uniform(rng, 0.4, 0.9) : 0.25;
  far.depth = far.kind == synth::ObstacleKind::Box ? uniform(rng, 0.3, 0.8) : far.width;
  far.height = uniform(rng, 1.0, 2.5);
  far.base = {side * uniform(rng, -0.4, 0.2), s.ground_y, uniform(rng, 7.5, 11.0)};
  far.texture_scale = uniform(rng, 1, 4);
  far.albedo = uniform(rng, 0.3, 0.75);
  far.texture_seed = seed * 31u + 3u;

  for (synth::Obstacle* o : {&box, &frame, &far}) {
    o->id = int(s.obstacles.size());
    s.obstacles.push_back(*o);
  }
  if (shape) *shape = kShapes[k];
  if (frame_near) *frame_near = near;
  if (frame_textured) *frame_textured = frame.textured;
  if (box_textured) *box_textured = box.textured;
  return s;
}

MonoScene render_mono_scene(unsigned seed, cv::Size size) {
  MonoScene m;
  m.seed = seed;
  m.scene = mono_scene(seed, &m.frame_shape, &m.frame_near, &m.frame_textured, &m.box_textured);
  const synth::SynthCamera cam = scene_rig(size.width, 0.12);
  m.pair = synth::render_mono_pair(m.scene, cam, seed, {}, scene_render_options(seed));
  m.camera = {cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::Mat()};
  m.pose_prev = to_isometry(m.pair.prev_pose);
  m.pose_cur = to_isometry(m.pair.cur_pose);
  return m;
}

}  // namespace uav::bench
