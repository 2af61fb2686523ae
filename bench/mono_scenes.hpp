// Rendered moving-camera pairs for the monocular pipeline's evaluation and benchmark: a near,
// weakly textured box 2-3 m ahead, an open frame (square, tall or wide; near or far; weak or
// strong texture), a farther textured obstacle, a textured ground and wall, texture scales
// varying from pair to pair.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "uav/synth.hpp"
#include "uav/triangulation.hpp"

namespace uav::bench {

/// One evaluation pair: the scene, the rendered views and what varies in it.
struct MonoScene {
  unsigned seed = 0;
  synth::SynthScene scene;
  synth::SynthMonoPair pair;
  PinholeCamera camera;
  Eigen::Isometry3d pose_prev, pose_cur;
  std::string frame_shape;  ///< "square", "tall" or "wide"
  bool frame_near = false, frame_textured = false, box_textured = false;
};

/// The scene of `seed` (deterministic): its obstacles in three lanes, mirrored for odd seeds.
/// * a box 2-3 m ahead, 0.7-1.3 m wide, 1.0-2.0 m high, nearly uniform (every other seed)
///   or with texture stretched 12-24x (smooth at pixel scale);
/// * an open frame whose shape cycles with the seed (square 1.8 x 1.8 m, tall 1.3 x 2.4 m,
///   wide 2.6 x 1.5 m), near (3.5-4.5 m) or far (5.5-7 m), textured or nearly uniform;
/// * a textured box or pole 7.5-11 m ahead in the middle lane;
/// ground and wall textured, their texture scale 1-2, the obstacles' textured albedos 0.3-0.75.
synth::SynthScene mono_scene(unsigned seed, std::string* shape = nullptr,
                             bool* frame_near = nullptr, bool* frame_textured = nullptr,
                             bool* box_textured = nullptr);

/// Renders the pair of `seed`: mono_scene(seed) seen by a 640x480 camera of focal 448 px that
/// moves 0.2-0.5 m within 1.2 rad of forward (render_mono_pair), image noise 1.5 grey levels.
MonoScene render_mono_scene(unsigned seed, cv::Size size = {640, 480});

}  // namespace uav::bench
