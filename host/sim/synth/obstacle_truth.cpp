// obstacle_truth: per-obstacle visible area, bounding box, depths and centroid from a view's
// label and depth maps, and the obstacle's 3-D bounds in the camera frame.
#include <algorithm>
#include <limits>

#include "uav/synth.hpp"

namespace uav::synth {

namespace {

// The obstacle's corners in its own frame (a pole as its bounding prism).
std::vector<Eigen::Vector3d> corners(const Obstacle& o) {
  std::vector<Eigen::Vector3d> out;
  for (int c = 0; c < 8; ++c)
    out.emplace_back(c & 1 ? o.width / 2 : -o.width / 2, c & 2 ? 0.0 : -o.height,
                     c & 4 ? o.depth / 2 : -o.depth / 2);
  return out;
}

}  // namespace

std::vector<ObstacleTruth> obstacle_truth(const SynthScene& scene, const SynthView& view) {
  const std::size_t n = scene.obstacles.size();
  std::vector<ObstacleTruth> truth(n);
  std::vector<std::vector<float>> depths(n);
  std::vector<int> x0(n, std::numeric_limits<int>::max()), y0(n, std::numeric_limits<int>::max());
  std::vector<int> x1(n, -1), y1(n, -1);
  const SynthCamera& cam = view.camera;
  for (int y = 0; y < view.labels.rows; ++y) {
    const int* l = view.labels.ptr<int>(y);
    const float* z = view.depth.ptr<float>(y);
    for (int x = 0; x < view.labels.cols; ++x) {
      if (l[x] < 0 || std::size_t(l[x]) >= n) continue;
      const std::size_t i = std::size_t(l[x]);
      depths[i].push_back(z[x]);
      x0[i] = std::min(x0[i], x);
      y0[i] = std::min(y0[i], y);
      x1[i] = std::max(x1[i], x);
      y1[i] = std::max(y1[i], y);
      truth[i].visible_centroid +=
          Eigen::Vector3d((x - cam.cx) / cam.fx * z[x], (y - cam.cy) / cam.fy * z[x], z[x]);
    }
  }
  const Eigen::Isometry3d world_to_camera = cam.pose.inverse();
  for (std::size_t i = 0; i < n; ++i) {
    const Obstacle& o = scene.obstacles[i];
    ObstacleTruth& t = truth[i];
    t.id = o.id;
    t.kind = o.kind;
    t.textured = o.textured;
    t.area_px = int(depths[i].size());
    if (t.area_px > 0) {
      t.bbox = cv::Rect(x0[i], y0[i], x1[i] - x0[i] + 1, y1[i] - y0[i] + 1);
      std::vector<float>& d = depths[i];
      t.min_depth = *std::min_element(d.begin(), d.end());
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      t.median_depth = d[d.size() / 2];
      t.visible_centroid /= double(t.area_px);
    }
    const Eigen::Isometry3d T = world_to_camera * obstacle_to_world(o);
    t.aabb_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    t.aabb_max = -t.aabb_min;
    for (const Eigen::Vector3d& c : corners(o)) {
      const Eigen::Vector3d p = T * c;
      t.aabb_min = t.aabb_min.cwiseMin(p);
      t.aabb_max = t.aabb_max.cwiseMax(p);
    }
  }
  return truth;
}

}  // namespace uav::synth
