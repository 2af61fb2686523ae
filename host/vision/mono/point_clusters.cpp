// clusters: the near pairs found once (one near_row per point over the later points), kept as
// lists, then the core test, the union of core pairs and the non-core points' first core
// neighbour read from the lists.
#include "mono/point_clusters.hpp"

#include <cstdint>
#include <cstring>

#include "mono/near_rows.hpp"

namespace uav::mono {

std::vector<int> clusters(const std::vector<MonoPoint>& pts, double px, double depth_ratio,
                          int core) {
  const std::size_t n = pts.size();
  NearPoints np;
  np.px2 = px * px;
  np.ratio1 = 1.0 + depth_ratio;
  for (const MonoPoint& q : pts) {
    np.x.push_back(q.pixel.x);
    np.y.push_back(q.pixel.y);
    np.z.push_back(q.point.z);
  }
  // The near pairs (i, j), i < j: up[first[i], first[i + 1]) holds i's j in ascending order.
  std::vector<std::uint8_t> row(n);
  std::vector<int> up, first{0}, neighbours(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    near_row(np, int(i), int(i) + 1, int(n), row.data());
    // Most of a row is 0: 8 flags a word, the set ones in ascending order.
    const std::size_t m = n - i - 1;
    std::size_t j = 0;
    for (; j + 8 <= m; j += 8) {
      std::uint64_t word;
      std::memcpy(&word, row.data() + j, sizeof word);
      for (; word != 0; word &= word - 1) {
        const std::size_t at = i + 1 + j + std::size_t(__builtin_ctzll(word) / 8);
        up.push_back(int(at));
        ++neighbours[at];
      }
    }
    for (; j < m; ++j)
      if (row[j]) {
        up.push_back(int(i + 1 + j));
        ++neighbours[i + 1 + j];
      }
    first.push_back(int(up.size()));
    neighbours[i] += first[i + 1] - first[i];
  }
  auto is_core = [&](std::size_t i) { return neighbours[i] >= core; };
  std::vector<int> label = groups_of_pairs(n, [&](const auto& unite) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_core(i)) continue;
      for (int e = first[i]; e < first[i + 1]; ++e)
        if (is_core(std::size_t(up[std::size_t(e)]))) unite(i, std::size_t(up[std::size_t(e)]));
    }
  });
  // A non-core point's first core neighbour: the earlier points near it (ascending: the lists
  // are filled by i ascending), then its later ones.
  std::vector<int> down_first{0};
  for (std::size_t i = 0; i < n; ++i)
    down_first.push_back(down_first[i] +
                         (is_core(i) ? 0 : neighbours[i] - (first[i + 1] - first[i])));
  std::vector<int> down(static_cast<std::size_t>(down_first[n]));
  std::vector<int> fill = down_first;  // where the next earlier point of each goes
  for (std::size_t i = 0; i < n; ++i)
    for (int e = first[i]; e < first[i + 1]; ++e) {
      const std::size_t j = std::size_t(up[std::size_t(e)]);
      if (!is_core(j)) down[std::size_t(fill[j]++)] = int(i);
    }
  for (std::size_t i = 0; i < n; ++i) {
    if (is_core(i)) continue;
    int to = -1;
    for (int e = down_first[i]; e < down_first[i + 1] && to < 0; ++e)
      if (is_core(std::size_t(down[std::size_t(e)]))) to = down[std::size_t(e)];
    for (int e = first[i]; e < first[i + 1] && to < 0; ++e)
      if (is_core(std::size_t(up[std::size_t(e)]))) to = up[std::size_t(e)];
    if (to >= 0) label[i] = label[std::size_t(to)];
  }
  return label;
}

}  // namespace uav::mono
