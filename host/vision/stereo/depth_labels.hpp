// One labelling of depth-continuous segments (union-find over 4-neighbours), shared by the
// band obstacles' layers and surfaces (relative depth steps) and the planar refit's surfaces
// (disparity steps): only the test of whether two neighbours join differs.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::stereo {

/// Labels the pixels of `box` with valid depth (> 0, below z_max) and, when `region` is not
/// empty, set in `region` into segments: 4-neighbours join when join(z_a, z_b) holds.
/// `region` (CV_8UC1) and `labels` (CV_32SC1, zero outside `box`) cover `ext` of the image,
/// `depth` (CV_32FC1) is the whole image. Returns the number of segments; labels are 1..n in
/// the order of each segment's first pixel (rows top-down, left to right).
template <class Join>
int label_depth_segments(const cv::Mat& region, const cv::Mat& depth, const cv::Rect& box,
                         const cv::Rect& ext, float z_max, Join join, cv::Mat& labels,
                         std::vector<int>& parent) {
  labels.create(ext.size(), CV_32SC1);
  labels.setTo(0);
  parent.assign(1, 0);
  auto find = [&](int i) {
    while (parent[std::size_t(i)] != i)
      i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    return i;
  };
  for (int y = box.y; y < box.y + box.height; ++y) {
    // Rows of region and labels start at column ext.x: index them with x - ext.x.
    const uchar* r = region.empty() ? nullptr : region.ptr<uchar>(y - ext.y);
    const float* z = depth.ptr<float>(y);
    const float* zu = y > box.y ? depth.ptr<float>(y - 1) : nullptr;
    int* l = labels.ptr<int>(y - ext.y);
    const int* lu = y > box.y ? labels.ptr<int>(y - 1 - ext.y) : nullptr;
    // The upper neighbour's label of the previous pixel when that label's set holds the
    // previous pixel (whose label is its root), else 0.
    int joined_up = 0;
    for (int x = box.x; x < box.x + box.width; ++x) {
      const int i = x - ext.x;
      if ((r && !r[i]) || !(z[x] > 0) || z[x] >= z_max) {
        joined_up = 0;
        continue;
      }
      // The left neighbour's label was set in the previous step, a root then and still.
      const int a = (x > box.x && l[i - 1] && join(z[x], z[x - 1])) ? l[i - 1] : 0;
      if (a && lu && lu[i] && lu[i] == joined_up) {
        // The upper neighbour's set already holds the left one: whether or not it joins
        // this pixel too, the label is a.
        l[i] = a;
        continue;
      }
      const int b = (lu && lu[i] && join(z[x], zu[x])) ? find(lu[i]) : 0;
      joined_up = b ? lu[i] : 0;
      if (!a && !b) {
        parent.push_back(int(parent.size()));
        l[i] = int(parent.size()) - 1;
      } else if (a && b && a != b) {
        parent[std::size_t(std::max(a, b))] = std::min(a, b);
        l[i] = std::min(a, b);
      } else {
        l[i] = a ? a : b;
      }
    }
  }
  // A parent is always a smaller label, so one ascending pass settles every label's final
  // number: a root takes the next one, any other label its parent's (settled before it).
  thread_local std::vector<int> final_label;
  std::vector<int>& out = final_label;
  out.assign(parent.size(), 0);
  int n = 0;
  for (std::size_t i = 1; i < parent.size(); ++i) {
    const std::size_t up = std::size_t(parent[i]);
    out[i] = up == i ? ++n : out[up];
  }
  for (int y = box.y; y < box.y + box.height; ++y) {
    int* l = labels.ptr<int>(y - ext.y);
    for (int i = box.x - ext.x; i < box.x + box.width - ext.x; ++i) l[i] = out[std::size_t(l[i])];
  }
  return n;
}

}  // namespace uav::stereo
