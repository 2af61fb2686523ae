// SceneTracer: nearest-hit ray casting against a SynthScene's ground, wall and obstacles
// (boxes, vertical cylinders, frames as four boxes) for the synthetic renderer (internal).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "uav/synth.hpp"

namespace uav::synth::detail {

/// What a ray hit.
struct SurfaceHit {
  double t = 0;  ///< ray parameter: the point is o + t d
  int label = kLabelSky;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< world, unit, towards the ray
  double u = 0, v = 0;                               ///< texture coordinates on the surface, metres
  unsigned seed = 0;                                 ///< texture seed of the surface (face)
  bool textured = true;
  double albedo = 0.5;
  double texture_scale = 1;  ///< Obstacle::texture_scale of the surface
};

/// The boxes making up a box or frame obstacle, in the obstacle's frame (centre, half size).
struct LocalBox {
  Eigen::Vector3d centre, half;
};
std::vector<LocalBox> obstacle_boxes(const Obstacle& o);

class SceneTracer {
 public:
  explicit SceneTracer(const SynthScene& scene);
  /// Nearest hit with t > 1e-9 of the ray o + t d (d need not be unit); false: the sky.
  bool trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SurfaceHit& hit) const;

 private:
  struct Box {
    Eigen::Matrix3d R;       // box (= obstacle) axes to world
    Eigen::Vector3d centre;  // world
    Eigen::Vector3d half;    // half extents
    Eigen::Vector3d offset;  // box centre in the obstacle frame (texture coordinates)
  };
  struct Group {  // one obstacle: world bounds, its boxes or its cylinder
    Eigen::Vector3d lo, hi;
    int first_box = 0, boxes = 0;
    bool cylinder = false;
    double cx = 0, cz = 0, radius = 0, y_top = 0, y_bottom = 0;
    int label = 0;
    unsigned seed = 0;
    bool textured = true;
    double albedo = 0.5, texture_scale = 1;
  };
  bool hit_box(const Box& b, const Group& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               SurfaceHit& hit) const;
  bool hit_cylinder(const Group& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    SurfaceHit& hit) const;

  const SynthScene& scene_;
  std::vector<Box> boxes_;
  std::vector<Group> groups_;
};

}  // namespace uav::synth::detail
