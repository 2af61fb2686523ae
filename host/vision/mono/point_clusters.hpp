// The merge's density clustering of triangulated points (near in the image and in relative
// depth), and the union-find its groups come from.
#pragma once
#include <cstddef>
#include <numeric>
#include <vector>

#include "uav/mono_detector.hpp"

namespace uav::mono {

/// Union-find over n items: `pairs(unite)` calls unite(i, j) for each linked pair; each item's
/// group label (the root of its tree: the same labels for the same calls in the same order).
template <class Pairs>
std::vector<int> groups_of_pairs(std::size_t n, const Pairs& pairs) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  pairs([&](std::size_t i, std::size_t j) { parent[find(int(i))] = find(int(j)); });
  std::vector<int> label(n);
  for (std::size_t i = 0; i < n; ++i) label[i] = find(int(i));
  return label;
}

/// Points linked when near in the image (pixel distance <= px) and in relative depth (within
/// depth_ratio), density-based: only points with at least `core` such neighbours link (a stray
/// point or a thin trail of them, e.g. ground points the plane missed, cannot chain two
/// obstacles together), the core pairs united in the order i < j by i then j; the others join
/// the group of their first core neighbour (by index) or stay alone. Each point's label.
std::vector<int> clusters(const std::vector<MonoPoint>& pts, double px, double depth_ratio,
                          int core);

}  // namespace uav::mono
