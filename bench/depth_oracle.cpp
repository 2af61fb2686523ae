// Depth oracle: union-find over 4-neighbours of the non-ground pixels nearer than a band.
#include "depth_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace uav::bench {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[std::size_t(i)] != i) {
    parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    i = parent[std::size_t(i)];
  }
  return i;
}

bool continuous(float a, float b) {
  return std::fabs(a - b) < kOracleDepthStep * std::min(a, b);
}

}  // namespace

BandResult depth_oracle_band(const synth::SynthView& view, double band_m, double min_area_px) {
  const int w = view.depth.cols, h = view.depth.rows;
  auto inside = [&](int x, int y) {
    const float z = view.depth.at<float>(y, x);
    return view.labels.at<int>(y, x) != synth::kLabelGround && z > 0 && z < band_m;
  };
  std::vector<int> parent(std::size_t(w) * std::size_t(h), -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!inside(x, y)) continue;
      const int i = y * w + x;
      parent[std::size_t(i)] = i;
      const float z = view.depth.at<float>(y, x);
      auto join = [&](int j, float zj) {
        if (parent[std::size_t(j)] < 0 || !continuous(z, zj)) return;
        parent[std::size_t(find_root(parent, i))] = find_root(parent, j);
      };
      if (x > 0) join(i - 1, view.depth.at<float>(y, x - 1));
      if (y > 0) join(i - w, view.depth.at<float>(y - 1, x));
    }
  struct Part {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    std::vector<float> z;
  };
  std::vector<int> part_of(parent.size(), -1);
  std::vector<Part> parts;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      if (parent[std::size_t(i)] < 0) continue;
      const int r = find_root(parent, i);
      if (part_of[std::size_t(r)] < 0) {
        part_of[std::size_t(r)] = int(parts.size());
        parts.emplace_back();
      }
      Part& p = parts[std::size_t(part_of[std::size_t(r)])];
      p.x0 = std::min(p.x0, x);
      p.y0 = std::min(p.y0, y);
      p.x1 = std::max(p.x1, x);
      p.y1 = std::max(p.y1, y);
      p.z.push_back(view.depth.at<float>(y, x));
    }
  BandResult band;
  band.max_distance_m = band_m;
  band.min_area_px = min_area_px;
  for (Part& p : parts) {
    if (double(p.z.size()) < min_area_px) continue;
    StereoObstacle o;
    o.id = int(band.obstacles.size());
    o.bbox_px = cv::Rect(p.x0, p.y0, p.x1 - p.x0 + 1, p.y1 - p.y0 + 1);
    o.area_px = double(p.z.size());
    o.min_distance_m = *std::min_element(p.z.begin(), p.z.end());
    std::nth_element(p.z.begin(), p.z.begin() + std::ptrdiff_t(p.z.size() / 2), p.z.end());
    o.median_distance_m = p.z[p.z.size() / 2];
    band.obstacles.push_back(o);
  }
  return band;
}

}  // namespace uav::bench
