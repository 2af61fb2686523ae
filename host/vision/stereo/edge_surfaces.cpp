// Surfaces at a band's far edge: gathered in one scan, judged by their depth percentiles.
#include "stereo/edge_surfaces.hpp"

#include <algorithm>

#include "stereo/depth_percentile.hpp"

namespace uav::stereo {

std::vector<SurfaceDepths> surface_depths(const cv::Mat& surfaces, const cv::Mat& depth,
                                          const std::vector<int>& labels) {
  std::vector<SurfaceDepths> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out[i].label = labels[i];
  if (labels.empty()) return out;
  std::vector<int> x0(labels.size(), surfaces.cols), x1(labels.size(), -1);
  std::vector<int> y0(labels.size(), surfaces.rows), y1(labels.size(), -1);
  // Each wanted label's entry by label (-1: not wanted); labels above the largest wanted one
  // are skipped with one comparison.
  const int top = *std::max_element(labels.begin(), labels.end());
  std::vector<int> entry(std::size_t(std::max(top, 0)) + 1, -1);
  for (std::size_t k = 0; k < labels.size(); ++k)
    if (labels[k] > 0) entry[std::size_t(labels[k])] = int(k);
  for (int y = 0; y < surfaces.rows; ++y) {
    const int* l = surfaces.ptr<int>(y);
    const float* z = depth.ptr<float>(y);
    for (int x = 0; x < surfaces.cols; ++x) {
      if (l[x] <= 0 || l[x] > top) continue;
      const int k = entry[std::size_t(l[x])];
      if (k < 0 || !(z[x] > 0)) continue;
      const std::size_t i = std::size_t(k);
      out[i].zs.push_back(z[x]);
      x0[i] = std::min(x0[i], x);
      x1[i] = std::max(x1[i], x);
      y0[i] = std::min(y0[i], y);
      y1[i] = std::max(y1[i], y);
    }
  }
  for (std::size_t k = 0; k < labels.size(); ++k)
    if (x1[k] >= 0) out[k].box = cv::Rect(x0[k], y0[k], x1[k] - x0[k] + 1, y1[k] - y0[k] + 1);
  return out;
}

EdgeVerdict edge_verdict(std::vector<float>& zs, double band_m, double tolerance) {
  if (zs.empty()) return EdgeVerdict::Apart;
  const double lo = percentile(zs, 0.1), hi = percentile(zs, 0.9), median = percentile(zs, 0.5);
  const bool near_edge = lo >= band_m / (1.0 + tolerance) && hi < band_m * (1.0 + tolerance);
  if (!near_edge || lo >= band_m || hi < band_m) return EdgeVerdict::Apart;
  return median < band_m ? EdgeVerdict::Inside : EdgeVerdict::Beyond;
}

}  // namespace uav::stereo
