// Loss diagnosis of the rendered-scene evaluation: box overlaps with the truths, the ground
// and band masks over the truth's pixels.
#include "scene_diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <vector>

namespace uav::bench {

namespace {

double covered(const cv::Rect& by, const cv::Rect& box) {
  return box.area() > 0 ? double((by & box).area()) / box.area() : 0.0;
}

// The box touching obstacle `id` side to side (random_scene's touching neighbour), or -1.
int touching_partner(const synth::SynthScene& scene, int id) {
  const auto& obs = scene.obstacles;
  for (const synth::Obstacle& q : obs) {
    if (q.id == id || std::abs(q.id - id) != 1) continue;
    const synth::Obstacle& a = obs[std::size_t(std::min(q.id, id))];
    const synth::Obstacle& b = obs[std::size_t(std::max(q.id, id))];
    if (a.kind != synth::ObstacleKind::Box || b.kind != synth::ObstacleKind::Box || a.yaw != b.yaw)
      continue;
    const Eigen::Vector3d l = synth::obstacle_to_world(a).inverse() * b.base;
    if (std::fabs(std::fabs(l.x()) - (a.width + b.width) / 2) < 1e-9) return q.id;
  }
  return -1;
}

std::string describe_obstacle(const synth::SynthScene& scene, const testkit::BandTruth& t) {
  const synth::Obstacle& o = scene.obstacles[std::size_t(t.id)];
  char buf[200];
  int n = std::snprintf(buf, sizeof buf, "#%d %s%s %dx%d px at %.2f m", t.id, to_string(o.kind),
                        o.textured ? "" : " (low-texture)", t.bbox.width, t.bbox.height,
                        t.median_depth);
  const double elevation = scene.ground_y - o.base.y();
  if (elevation > 0 && n < int(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - std::size_t(n), ", hanging %.2f m", elevation);
  const int partner = touching_partner(scene, t.id);
  if (partner >= 0 && n < int(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - std::size_t(n), ", touching #%d", partner);
  if (o.texture_scale != 1 && n < int(sizeof buf))
    std::snprintf(buf + n, sizeof buf - std::size_t(n), ", texture x%.0f", o.texture_scale);
  return buf;
}

// Share of the truth's band pixels (label id, 0 < z < band) that are set in `mask`.
double share_in(const synth::SynthView& view, int id, double band_m, const cv::Mat& mask) {
  int total = 0, in = 0;
  for (int y = 0; y < view.labels.rows; ++y)
    for (int x = 0; x < view.labels.cols; ++x) {
      const float z = view.depth.at<float>(y, x);
      if (view.labels.at<int>(y, x) != id || !(z > 0 && z < band_m)) continue;
      ++total;
      in += !mask.empty() && mask.at<std::uint8_t>(y, x) != 0;
    }
  return total ? double(in) / total : 0.0;
}

}  // namespace

const char* to_string(LossCause c) {
  switch (c) {
    case LossCause::Merged:
      return "merged";
    case LossCause::Touching:
      return "touching";
    case LossCause::Small:
      return "small";
    case LossCause::Split:
      return "split";
    case LossCause::Partial:
      return "partial";
    case LossCause::Ground:
      return "ground";
    case LossCause::Mask:
      return "mask";
  }
  return "?";
}

Loss diagnose_loss(const synth::SynthScene& scene, const synth::SynthView& view,
                   const StereoResult& r, std::size_t band,
                   const std::vector<testkit::BandTruth>& truths, std::size_t truth,
                   double min_area_m2) {
  const BandResult& b = r.bands[band];
  const testkit::BandTruth& t = truths[truth];
  Loss loss;
  char buf[320];
  int pieces = 0, biggest = -1;
  double best_cover = 0;
  for (std::size_t d = 0; d < b.obstacles.size(); ++d) {
    const double c = covered(b.obstacles[d].bbox_px, t.bbox);
    pieces += c > 0.15;
    if (c > best_cover) {
      best_cover = c;
      biggest = int(d);
    }
  }
  const std::string what = describe_obstacle(scene, t);
  if (biggest >= 0 && best_cover > 0.5) {
    const cv::Rect box = b.obstacles[std::size_t(biggest)].bbox_px;
    std::string others;
    loss.merged = {int(truth)};
    for (std::size_t k = 0; k < truths.size(); ++k)
      if (k != truth && covered(box, truths[k].bbox) > 0.5) {
        others += " #" + std::to_string(truths[k].id);
        loss.merged.push_back(int(k));
      }
    if (!others.empty() || box.area() > 2 * t.bbox.area()) {
      const int partner = touching_partner(scene, t.id);
      bool with_partner = false;
      for (int k : loss.merged) with_partner |= truths[std::size_t(k)].id == partner;
      loss.cause = partner >= 0 && with_partner ? LossCause::Touching : LossCause::Merged;
      loss.detection = biggest;
      std::snprintf(buf, sizeof buf, "%s: merged into a %dx%d box (IoU %.2f) with%s", what.c_str(),
                    box.width, box.height, testkit::iou(box, t.bbox),
                    others.empty() ? " background" : others.c_str());
      loss.text = buf;
      return loss;
    }
  }
  if (pieces >= 2) {
    loss.cause = LossCause::Split;
    std::snprintf(buf, sizeof buf, "%s: split into %d boxes", what.c_str(), pieces);
  } else if (biggest >= 0 && best_cover > 0.05) {
    const cv::Rect box = b.obstacles[std::size_t(biggest)].bbox_px;
    loss.cause = LossCause::Partial;
    std::snprintf(buf, sizeof buf, "%s: only a %dx%d box at (%d,%d) covers %.0f %% (IoU %.2f)",
                  what.c_str(), box.width, box.height, box.x, box.y, 100 * best_cover,
                  testkit::iou(box, t.bbox));
  } else {
    const double ground = share_in(view, t.id, b.max_distance_m, r.ground_mask);
    const double mask = share_in(view, t.id, b.max_distance_m, b.mask);
    const synth::SynthCamera& cam = view.camera;
    const double area_m2 = t.area_px * t.median_depth * t.median_depth / (cam.fx * cam.fy);
    const bool cut = (t.bbox.y == 0 && t.bbox.br().y == view.depth.rows) ||
                     (t.bbox.x == 0 && t.bbox.br().x == view.depth.cols);
    loss.cause = ground > 0.3                    ? LossCause::Ground
                 : area_m2 < min_area_m2 && !cut ? LossCause::Small
                                                 : LossCause::Mask;
    std::snprintf(buf, sizeof buf,
                  "%s: no box; %.3f m^2 seen, %.0f %% of its pixels marked ground, %.0f %% in "
                  "a kept obstacle (ground plane n=(%.2f %.2f %.2f) d=%.2f)",
                  what.c_str(), area_m2, 100 * ground, 100 * mask,
                  r.ground ? r.ground->normal[0] : 0.0, r.ground ? r.ground->normal[1] : 0.0,
                  r.ground ? r.ground->normal[2] : 0.0, r.ground ? r.ground->d : 0.0);
  }
  loss.text = buf;
  return loss;
}

std::string describe_false_box(const synth::SynthView& view, const BandResult& band,
                               std::size_t detection) {
  const cv::Rect box =
      band.obstacles[detection].bbox_px & cv::Rect(0, 0, view.labels.cols, view.labels.rows);
  std::map<int, int> count;
  std::map<int, std::vector<float>> depths;  // true depths of each label's covered pixels
  int total = 0;
  for (int y = box.y; y < box.br().y; ++y)
    for (int x = box.x; x < box.br().x; ++x) {
      if (band.mask.empty() || band.mask.at<std::uint8_t>(y, x) == 0) continue;
      const int label = view.labels.at<int>(y, x);
      ++count[label];
      depths[label].push_back(view.depth.at<float>(y, x));
      ++total;
    }
  char buf[96];
  std::snprintf(buf, sizeof buf, "box %dx%d at (%d,%d), %.2f m:", box.width, box.height, box.x,
                box.y, band.obstacles[detection].median_distance_m);
  std::string out = buf;
  for (const auto& [label, n] : count) {
    if (n * 10 < total) continue;
    const std::string name = label == synth::kLabelGround ? "ground"
                             : label == synth::kLabelWall ? "wall"
                             : label == synth::kLabelSky  ? "sky"
                                                          : "#" + std::to_string(label);
    std::vector<float>& z = depths[label];
    std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(z.size() / 2), z.end());
    std::snprintf(buf, sizeof buf, " %s %.0f %% (true %.2f m)", name.c_str(), 100.0 * n / total,
                  double(z[z.size() / 2]));
    out += buf;
  }
  return out;
}

}  // namespace uav::bench
