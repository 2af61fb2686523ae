// The rendered scene sets of uav_eval_scenes: what a set varies (texture, texture scale,
// hanging, touching and near obstacles) and the rigs it is seen with (size, baseline).
#pragma once
#include <string>
#include <vector>

#include "uav/synth.hpp"

namespace uav::bench {

/// One kind of scene: its name on the command line and in the table, and its options.
struct SceneKind {
  std::string name;
  std::string what;  ///< one line for the table's legend
  synth::SceneOptions options;
};

/// textured, low-texture, smooth, hanging, touching, near, mixed (see scene_sets.cpp).
const std::vector<SceneKind>& scene_kinds();

/// The rig of a set: 60-ish degrees (focal 0.7 width), the given size and baseline.
synth::SynthCamera scene_rig(int width, double baseline_m);

/// Render options of every set: supersampling 2, image noise sigma 1.5, 2 threads.
synth::RenderOptions scene_render_options(unsigned seed);

}  // namespace uav::bench
