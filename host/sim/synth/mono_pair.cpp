// render_mono_pair: two views of one camera translated by a seeded random step.
#include <cmath>
#include <random>

#include "uav/error.hpp"
#include "uav/synth.hpp"

namespace uav::synth {

SynthMonoPair render_mono_pair(const SynthScene& scene, const SynthCamera& camera, unsigned seed,
                               const MonoOptions& mono, const RenderOptions& options) {
  if (!(mono.min_step > 0) || !(mono.max_step >= mono.min_step) || !(mono.max_angle >= 0) ||
      !(mono.dt > 0))
    throw Error(ErrorCode::InvalidArgument,
                "render_mono_pair: need 0 < min_step <= max_step, max_angle >= 0, dt > 0");
  std::mt19937 rng(seed);
  const double step = std::uniform_real_distribution<double>(mono.min_step, mono.max_step)(rng);
  const double angle = std::uniform_real_distribution<double>(-mono.max_angle, mono.max_angle)(rng);
  const Eigen::Vector3d move_camera(step * std::sin(angle), 0.0, step * std::cos(angle));
  Eigen::Isometry3d cur = camera.pose;
  cur.translation() += camera.pose.linear() * move_camera;

  SynthMonoPair pair;
  pair.prev = render_view(scene, camera, camera.pose, options);
  RenderOptions second = options;
  second.noise_seed = options.noise_seed + 0x77u;
  pair.cur = render_view(scene, camera, cur, second);
  pair.prev_pose = to_pose(mono.t0, camera.pose);
  pair.cur_pose = to_pose(mono.t0 + mono.dt, cur);
  pair.prev_obstacles = obstacle_truth(scene, pair.prev);
  pair.cur_obstacles = obstacle_truth(scene, pair.cur);
  return pair;
}

}  // namespace uav::synth
