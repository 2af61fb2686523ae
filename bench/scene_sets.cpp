// Scene kinds of the rendered-scene evaluation. Every kind but low-texture and mixed keeps
// all obstacles textured, so that a loss in it comes from what the kind varies.
#include "scene_sets.hpp"

namespace uav::bench {

namespace {

SceneKind kind(std::string name, std::string what, double low_texture_fraction) {
  SceneKind k{std::move(name), std::move(what), {}};
  k.options.low_texture_fraction = low_texture_fraction;
  return k;
}

std::vector<SceneKind> make_kinds() {
  std::vector<SceneKind> kinds;
  kinds.push_back(kind("textured", "every obstacle textured", 0));
  kinds.push_back(kind("low-texture", "every obstacle nearly uniform (faint noise)", 1));
  SceneKind smooth = kind("smooth",
                          "textures stretched 8-32x (finest features 2.8-11 cm: smooth over "
                          "9x7 px when near), ground and wall 4x",
                          0);
  smooth.options.texture_scale_min = 8;
  smooth.options.texture_scale_max = 32;
  smooth.options.background_texture_scale = 4;
  kinds.push_back(smooth);
  SceneKind hanging = kind("hanging", "60 % of the boxes hang 0.4-1.6 m above the ground", 0);
  hanging.options.hanging_fraction = 0.6;
  kinds.push_back(hanging);
  SceneKind touching =
      kind("touching", "70 % of the boxes get a box touching their side, fronts within 4 %", 0);
  touching.options.touching_fraction = 0.7;
  kinds.push_back(touching);
  SceneKind near = kind("near", "half the free-standing obstacles 0.6-1.3 m ahead", 0);
  near.options.near_fraction = 0.5;
  kinds.push_back(near);
  SceneKind mixed = kind("mixed",
                         "all of it at once, milder: 25 % low-texture, scale 1-16, 30 % "
                         "hanging, 30 % touching, 25 % near",
                         0.25);
  mixed.options.texture_scale_max = 16;
  mixed.options.background_texture_scale = 2;
  mixed.options.hanging_fraction = 0.3;
  mixed.options.touching_fraction = 0.3;
  mixed.options.near_fraction = 0.25;
  kinds.push_back(mixed);
  return kinds;
}

}  // namespace

const std::vector<SceneKind>& scene_kinds() {
  static const std::vector<SceneKind> kinds = make_kinds();
  return kinds;
}

synth::SynthCamera scene_rig(int width, double baseline_m) {
  return synth::SynthCamera::make({width, width * 3 / 4}, 0.7 * width, baseline_m);
}

synth::RenderOptions scene_render_options(unsigned seed) {
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  ro.noise_seed = seed * 2654435761u + 1u;
  ro.threads = 2;
  return ro;
}

}  // namespace uav::bench
